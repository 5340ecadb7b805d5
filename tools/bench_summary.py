#!/usr/bin/python3
"""Summarizes a `lucent bench` CSV as Markdown: the Pareto points (frame
time over unlit against the 99.9th-percentile error) per scene, and the
frame time per added light per method (least-squares slope of the
`lights` sweep).

    tools/bench_summary.py RESULTS.csv
"""
import os
import sys

from bench_csv import load, pareto  # beside this script


def slope(points):
    n = len(points)
    if n < 2:
        return None
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx > 0 else None


def setting(r):
    parts = []
    if r["sweep"] == "map_size":
        parts.append(f"map {r['map_size']}")
    elif r["sweep"] == "map_format":
        parts.append(f"map {r['map_format']}")
    elif r["sweep"] == "budget":
        parts.append(f"budget {r['budget']}")
    elif r["sweep"] == "k":
        parts.append(f"K {r['lights_per_pass']}")
    elif r["sweep"] == "lights":
        parts.append(f"{r['lights']} lights")
    return ", ".join(parts) or "defaults"


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: bench_summary.py RESULTS.csv\n")
        return 2
    try:
        rows = load(argv[1])
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"bench_summary.py: {argv[1]}: {e}\n")
        return 3
    for scene in sorted({r["scene"] for r in rows}):
        mine = [r for r in rows if r["scene"] == scene]
        full = [r for r in mine if r["sweep"] != "lights"]
        print(f"Pareto points, {os.path.basename(scene)} ({mine[0]['width']}x{mine[0]['height']}):\n")
        print("| method | setting | frame / unlit | frame / reference | p99.9 | max | fragments |")
        print("|---|---|---|---|---|---|---|")
        for r in pareto(full, lambda r: r["ratio"], lambda r: r["err"]):
            print(f"| {r['method']} | {setting(r)} | {r['ratio']:.2f} | {float(r['ratio_reference']):.2f} | "
                  f"{r['err']} | {r['max_err']} | {int(r['fragments_shaded']):,} |")
        print()
        sweep = [r for r in mine if r["sweep"] == "lights"]
        if sweep:
            print(f"Frame time per added light, {os.path.basename(scene)} (slope over "
                  f"{', '.join(sorted({r['lights'] for r in sweep}, key=int))} lights, and the full scene):\n")
            print("| method | ms per light | ms per light / unlit frame |")
            print("|---|---|---|")
            for method in ["accumulate", "multi", "auto", "reference"]:
                pts = [(int(r["lights"]), r["ms"]) for r in sweep if r["method"] == method]
                pts += [(int(r["lights"]), r["ms"]) for r in mine if r["method"] == method and r["sweep"] == "default"]
                unlit = [float(r["unlit_ms"]) for r in sweep if r["method"] == method]
                s = slope(pts)
                if s is not None:
                    u = sorted(unlit)[len(unlit) // 2] if unlit else 0
                    print(f"| {method} | {s:.3f} | {s / u:.3f} |" if u else f"| {method} | {s:.3f} | |")
            print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
