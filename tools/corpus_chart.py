#!/usr/bin/python3
"""Charts a `lucent bench --corpus` CSV: per device, the share of scenes
whose 99.9th-percentile error (top row) and largest error (bottom row) is
at most x levels, one line per method (docs/accuracy.md).

    tools/corpus_chart.py SWEEP.csv CHART.png      (also writes CHART.svg)

The dashed lines are the bounds of docs/accuracy.md ("Bounds"): p99.9 3
for auto, accumulate, multi and merged, max 12 for auto. Runs on Debian's
python3-matplotlib (hence /usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEVICES = [("driver", "this driver"), ("minimum", "GLES2-minimum"), ("mali400", "Mali-400-class")]
METHODS = ["auto", "accumulate", "multi", "merged", "radial", "volume", "modulate", "vertex", "reference_mediump"]
STYLES = {"auto": "-", "accumulate": "-", "multi": "-", "merged": "-", "radial": "--", "volume": "--",
          "modulate": ":", "vertex": ":", "reference_mediump": "-."}


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        if r["ok"] != "1":
            continue
        out.append({"device": r["device"], "method": r["method"], "p999": int(r["p999"]), "max": int(r["max"])})
    return out


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: corpus_chart.py SWEEP.csv CHART.png\n")
        return 2
    src, png = argv[1], argv[2]
    try:
        rows = load(src)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"corpus_chart.py: {src}: {e}\n")
        return 3
    devices = [d for d in DEVICES if any(r["device"] == d[0] for r in rows)]
    if not devices:
        sys.stderr.write(f"corpus_chart.py: {src}: no rows\n")
        return 3
    fig, axes = plt.subplots(2, len(devices), figsize=(5.2 * len(devices), 8.5), squeeze=False)
    for col, (key, title) in enumerate(devices):
        for row, (figure, bound) in enumerate([("p999", 3), ("max", 12)]):
            ax = axes[row][col]
            for method in METHODS:
                values = sorted(r[figure] for r in rows if r["device"] == key and r["method"] == method)
                if not values:
                    continue
                n = len(values)
                # The share of scenes at or below each level: a step per value.
                xs, ys = [0], [0.0]
                for i, v in enumerate(values):
                    xs += [v, v]
                    ys += [ys[-1], (i + 1) / n]
                xs.append(255)
                ys.append(1.0)
                ax.plot(xs, ys, STYLES[method], label=method, linewidth=1.2)
            ax.axvline(bound, color="grey", linestyle="--", linewidth=0.8)
            ax.set_xscale("symlog", linthresh=4)
            ax.set_xlim(0, 255)
            ax.set_ylim(0, 1.01)
            ax.grid(True, which="both", alpha=0.3)
            ax.set_title(f"{title}: per-scene {'p99.9' if figure == 'p999' else 'max'}")
            ax.set_xlabel("levels against reference (8-bit)")
            ax.set_ylabel("share of scenes at or below")
    axes[0][0].legend(fontsize=8, loc="lower right")
    pairs = len({(r["device"], r["method"]) for r in rows})
    fig.suptitle(f"lucent bench --corpus: {len(rows) // max(pairs, 1)} scenes a method")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    fig.savefig(os.path.splitext(png)[0] + ".svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
