#!/usr/bin/python3
"""Charts a `lucent bench` CSV: speed against accuracy (docs/architecture.md, "Measuring").

    tools/chart.py RESULTS.csv CHART.png      (also writes CHART.svg)

Left panel: frame time over unlit's (measured interleaved, so it holds on a
noisy machine) against the 99.9th-percentile error in 8-bit levels. Right
panel: the same errors against fragments shaded, a cost that carries over
to GPUs where llvmpipe's prices for fetches and blending do not. One marker
per method, points of a sweep joined, the Pareto front drawn per panel.
Runs on Debian's python3-matplotlib (hence /usr/bin/python3).
"""
import datetime
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bench_csv import load, pareto  # noqa: E402  (beside this script)

MARKERS = {"unlit": "x", "vertex": "v", "modulate": "s", "accumulate": "D", "multi": "o",
           "merged": "P", "radial": "h", "volume": "8", "auto": "*", "reference": "^"}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: chart.py RESULTS.csv CHART.png\n")
        return 2
    src, png = argv[1], argv[2]
    try:
        rows = load(src)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"chart.py: {src}: {e}\n")
        return 3
    # The lights sweep renders other scenes (the first n lights): it gives
    # the per-light slopes (tools/bench_summary.py), not points of this front.
    rows = [r for r in rows if r["sweep"] != "lights"]
    if not rows:
        sys.stderr.write(f"chart.py: {src}: no rows\n")
        return 3

    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
    panels = [("ratio", "frame time / unlit (interleaved medians)"), ("frags", "fragments shaded per frame")]
    for ax, (key, label) in zip(axes, panels):
        # Error 0 (the reference) sits on the symlog axis' linear part.
        for method in MARKERS:
            mine = [r for r in rows if r["method"] == method]
            if not mine:
                continue
            ax.scatter([r[key] for r in mine], [r["err"] for r in mine], marker=MARKERS[method], label=method, s=36)
            for sweep in sorted({r["sweep"] for r in mine if r["sweep"] != "default"}):
                pts = sorted((r[key], r["err"]) for r in mine if r["sweep"] == sweep)
                if len(pts) > 1:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], linewidth=0.7, alpha=0.6)
        scene_names = sorted({r["scene"] for r in rows})
        for i, scene in enumerate(scene_names):
            front = pareto([(r[key], r["err"]) for r in rows if r["scene"] == scene], lambda p: p[0], lambda p: p[1])
            name = "Pareto front" + (f" ({os.path.basename(scene)})" if len(scene_names) > 1 else "")
            ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="black", linewidth=1.2,
                    linestyle=["-", "--", ":", "-."][i % 4], label=name)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=0)
        ax.set_xlabel(label)
        ax.set_ylabel("99.9th percentile error (8-bit levels vs reference)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper right")
    first = rows[0]
    scenes = ", ".join(sorted({os.path.basename(r["scene"]) for r in rows}))
    fig.suptitle(f"lucent bench: {scenes}")
    fig.text(0.5, 0.01, f"{first['gl_renderer']}, {first['width']}x{first['height']}, "
             f"{datetime.date.today().isoformat()}", ha="center", fontsize=9)
    fig.tight_layout(rect=(0, 0.03, 1, 0.95))
    base = png[:-4] if png.endswith(".png") else png
    try:
        fig.savefig(base + ".png", dpi=110)
        fig.savefig(base + ".svg")
    except OSError as e:
        sys.stderr.write(f"chart.py: {png}: {e}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
