#!/usr/bin/env python3
"""The oracle (docs/planner.md, "The oracle"): from `lucent bench` CSVs, auto's
frame time against the fastest fixed method and setting that meets the same
error target, per scene, and the distribution of auto / fastest.

Each row's time is taken as its ratio to the unlit frames timed beside it
(ratio_unlit), so rows timed minutes apart compare despite the machine's
drift. Candidates are every row of the scene but auto's own, the lights
sweep (fewer lights) and the profile sweep; a candidate meets the target
where its p99.9 is at most TARGET levels (default 3).

Usage: oracle.py [--target L] RESULTS.csv... > oracle.md"""
import csv
import statistics
import sys


def main(argv):
    target = 3.0
    if len(argv) > 2 and argv[1] == "--target":
        target = float(argv[2])
        argv = argv[2:]
    rows = []
    for path in argv[1:]:
        with open(path) as f:
            rows += list(csv.DictReader(f))
    if not rows:
        sys.exit("oracle.py: no rows (usage: oracle.py [--target L] RESULTS.csv...)")
    scenes = {}
    for r in rows:
        scenes.setdefault(r["scene"], []).append(r)
    out, ratios = [], []
    for scene, rs in scenes.items():
        auto = [r for r in rs if r["method"] == "auto" and r["sweep"] == "default"]
        fixed = [r for r in rs if r["method"] not in ("auto", "unlit") and r["sweep"] not in ("lights", "profile")
                 and int(r["p999_err"]) <= target]
        if not auto or not fixed:
            continue
        a = auto[0]
        best = min(fixed, key=lambda r: float(r["ratio_unlit"]))
        ratio = float(a["ratio_unlit"]) / float(best["ratio_unlit"])
        ratios.append(ratio)
        setting = best["sweep"] if best["sweep"] == "default" else best["sweep"] + " " + {
            "map_size": best["map_size"], "map_format": best["map_format"], "cookie_size": best["shape_size"],
            "table_size": best["shape_size"], "volume_size": best["shape_size"], "lambert": best["lambert"],
            "budget": best["budget"], "k": best["lights_per_pass"]}.get(best["sweep"], "")
        out.append((scene, a, best, setting, ratio))
    print(f"Target: p99.9 <= {target:g} levels. {rows[0]['gl_renderer']}, {rows[0]['width']}x{rows[0]['height']}.\n")
    print("| scene | auto / unlit | auto p99.9 | fastest fixed (setting) | its / unlit | its p99.9 | auto / fastest |")
    print("|---|---|---|---|---|---|---|")
    for scene, a, best, setting, ratio in sorted(out, key=lambda x: -x[4]):
        name = scene.split("/")[-1]
        print(f"| {name} | {float(a['ratio_unlit']):.2f} | {a['p999_err']}{'' if int(a['p999_err']) <= target else ' (past the target)'} "
              f"| {best['method']} ({setting}) | {float(best['ratio_unlit']):.2f} | {best['p999_err']} | {ratio:.2f} |")
    if ratios:
        n = len(ratios)
        print(f"\n{n} scenes: auto / fastest median {statistics.median(ratios):.2f}, largest {max(ratios):.2f}; "
              f"<= 1.1 in {sum(r <= 1.1 for r in ratios)} ({100 * sum(r <= 1.1 for r in ratios) / n:.0f}%), "
              f"<= 1.5 in {sum(r <= 1.5 for r in ratios)} ({100 * sum(r <= 1.5 for r in ratios) / n:.0f}%).")


if __name__ == "__main__":
    main(sys.argv)
