#!/usr/bin/python3
"""The tiles' growth chart (docs/planner.md, "Growth"): from a `lucent bench`
CSV of a lights sweep, fragments shaded and texel fetches against the
pixels the lights' footprints cover (the CSV's footprint_pixels), and the
frame time over unlit's, per method, on log-log axes. Cost that follows
footprint area runs parallel to the y = x line; cost that follows light
count times surface runs above it.

    tools/growth_chart.py RESULTS.csv CHART.png      (also writes CHART.svg)

Runs on Debian's python3-matplotlib (hence /usr/bin/python3)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"auto": ("*", "C0"), "multi": ("o", "C1"), "accumulate": ("D", "C2"), "reference": ("^", "C3")}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: growth_chart.py RESULTS.csv CHART.png\n")
        return 2
    with open(argv[1]) as f:
        rows = [r for r in csv.DictReader(f) if r["sweep"] == "lights" and float(r["footprint_pixels"]) > 0]
    if not rows:
        sys.stderr.write(f"growth_chart.py: {argv[1]}: no lights-sweep rows with footprints\n")
        return 3
    fig, axes = plt.subplots(1, 3, figsize=(16.5, 4.8))
    panels = (("fragments_shaded", "fragments shaded"), ("texel_fetches", "texel fetches"),
              ("ratio_unlit", "frame time / unlit"))
    for ax, (key, label) in zip(axes, panels):
        for method, (marker, colour) in STYLE.items():
            pts = sorted((float(r["footprint_pixels"]), float(r[key]), int(r["lights"]))
                         for r in rows if r["method"] == method)
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=colour, label=method)
            if method == "auto":
                for x, y, n in pts:
                    ax.annotate(f"{n}", (x, y), textcoords="offset points", xytext=(4, -10), fontsize=7)
        if key != "ratio_unlit":
            lo = min(float(r["footprint_pixels"]) for r in rows)
            hi = max(float(r["footprint_pixels"]) for r in rows)
            ax.plot([lo, hi], [lo, hi], color="0.6", linestyle=":", label="y = footprint pixels")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("pixels the lights' footprints cover (summed)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    # Outside the panels, so that it covers no data.
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center left", bbox_to_anchor=(0.905, 0.5), fontsize=8, frameon=False)
    first = rows[0]
    fig.suptitle(f"{os.path.basename(first['scene'])}: lights sweep (auto's points labelled by light count); "
                 f"{first['gl_renderer']}, {first['width']}x{first['height']}", fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.9, 1))
    fig.savefig(argv[2], dpi=100)
    fig.savefig(os.path.splitext(argv[2])[0] + ".svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
