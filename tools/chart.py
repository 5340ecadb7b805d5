#!/usr/bin/python3
"""Charts a `lucent bench` CSV: speed against accuracy (docs/methods.md, "Speed against accuracy").

    tools/chart.py RESULTS.csv CHART.png      (also writes CHART.svg)

Small multiples: a row per scene. Left: frame time over unlit's (measured
interleaved, so it holds on a noisy machine) against the 99.9th-percentile
error in 8-bit levels. Right: the same errors against texel fetches a frame,
a cost that carries over to GPUs where llvmpipe's prices do not; methods
that fetch alike are set a little apart (dodged) so that none hides another.
A colour and marker per method, the same in every panel; a sweep's points
joined; the Pareto front drawn and its points ringed and labelled with their
method and setting. Error 0 (exact) has a row of its own under the log axis.
The legend sits outside the panels. Runs on Debian's python3-matplotlib
(hence /usr/bin/python3).
"""
import datetime
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import EngFormatter, FuncFormatter, LogLocator, NullLocator  # noqa: E402

from bench_csv import load, pareto  # noqa: E402  (beside this script)

METHODS = ["unlit", "vertex", "modulate", "accumulate", "multi", "merged", "radial", "volume", "auto", "reference"]
MARKERS = {"unlit": "x", "vertex": "v", "modulate": "s", "accumulate": "D", "multi": "o",
           "merged": "P", "radial": "h", "volume": "8", "auto": "*", "reference": "^"}
COLOURS = dict(zip(METHODS, plt.get_cmap("tab10").colors))
ZERO = 0.35       # where error 0 is drawn: below the log axis' 1
ZERO_LINE = 0.6   # the line that sets that row apart
TOP = 400


def setting(r):
    """The row's setting as the bench's progress names it: "map_size 64"."""
    s = r["sweep"]
    value = {"map_size": r["map_size"], "map_format": r["map_format"], "cookie_size": r["shape_size"],
             "table_size": r["shape_size"], "volume_size": r["shape_size"], "lambert": r["lambert"],
             "budget": r["budget"], "k": r["lights_per_pass"], "profile": r.get("profile", "")}.get(s)
    return s if s == "default" or value is None else f"{s} {value}"


def y_of(err):
    return ZERO if err == 0 else err


def panel(ax, rows, key, xlabel, dodge):
    present = [m for m in METHODS if any(r["method"] == m for r in rows)]
    # Methods that share a cost are set apart by a few percent, in a fixed order.
    shift = {m: (1 + 0.025 * (i - (len(present) - 1) / 2)) if dodge else 1 for i, m in enumerate(present)}
    for m in present:
        mine = [r for r in rows if r["method"] == m]
        xs = [r[key] * shift[m] for r in mine]
        ax.scatter(xs, [y_of(r["err"]) for r in mine], marker=MARKERS[m], color=COLOURS[m], s=38, zorder=3)
        for sweep in sorted({r["sweep"] for r in mine if r["sweep"] != "default"}):
            pts = sorted((r[key] * shift[m], y_of(r["err"])) for r in mine if r["sweep"] == sweep)
            if len(pts) > 1:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color=COLOURS[m], linewidth=0.8, alpha=0.55, zorder=2)
    front = pareto(rows, lambda r: r[key], lambda r: r["err"])
    fx = [r[key] * shift[r["method"]] for r in front]
    fy = [y_of(r["err"]) for r in front]
    ax.step(fx, fy, where="post", color="black", linewidth=1.1, zorder=1)
    ax.scatter(fx, fy, s=150, facecolors="none", edgecolors="black", linewidths=1.0, zorder=4)
    for r, x, y in zip(front, fx, fy):
        ax.annotate(f"{r['method']}, {setting(r)}", (x, y), xytext=(6, 5), textcoords="offset points", fontsize=7,
                    zorder=5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(ZERO * 0.7, TOP)
    ax.axhline(ZERO_LINE, color="grey", linewidth=0.8, linestyle="--")
    ax.set_yticks([ZERO, 1, 3, 10, 30, 100, 255])
    ax.set_yticklabels(["0 (exact)", "1", "3", "10", "30", "100", "255"])
    ax.minorticks_off()
    # 1, 2, 5 a decade, as numbers (1.5x reads better than 10^0.18).
    ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_major_formatter(EngFormatter(sep="") if key == "fetches" else FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel(xlabel)
    ax.grid(True, which="major", alpha=0.3)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: chart.py RESULTS.csv CHART.png\n")
        return 2
    src, png = argv[1], argv[2]
    try:
        rows = load(src)
        for r in rows:
            r["fetches"] = float(r["texel_fetches"])
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"chart.py: {src}: {e}\n")
        return 3
    # The lights sweep renders other scenes (the first n lights): it gives
    # the per-light slopes (tools/bench_summary.py), not points of this front.
    rows = [r for r in rows if r["sweep"] != "lights"]
    if not rows:
        sys.stderr.write(f"chart.py: {src}: no rows\n")
        return 3

    scenes = sorted({r["scene"] for r in rows})
    fig, axes = plt.subplots(len(scenes), 2, figsize=(14, 4.6 * len(scenes) + 0.8), squeeze=False)
    for row_axes, scene in zip(axes, scenes):
        mine = [r for r in rows if r["scene"] == scene]
        panel(row_axes[0], mine, "ratio", "frame time / unlit (interleaved medians)", dodge=False)
        panel(row_axes[1], mine, "fetches", "texel fetches a frame (methods that fetch alike set apart)", dodge=True)
        row_axes[0].set_ylabel(f"{os.path.basename(scene)}\n99.9th percentile error\n(8-bit levels vs reference)")
        row_axes[0].set_title(os.path.basename(scene), fontsize=10, loc="left")
    present = [m for m in METHODS if any(r["method"] == m for r in rows)]
    handles = [Line2D([], [], marker=MARKERS[m], color=COLOURS[m], linestyle="none", markersize=7, label=m) for m in present]
    handles.append(Line2D([], [], color="black", linewidth=1.1, marker="o", markerfacecolor="none", markersize=10,
                          label="Pareto front"))
    handles.append(Line2D([], [], color="grey", linewidth=0.8, alpha=0.6, label="one setting swept"))
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(0.865, 0.5), fontsize=9, frameon=False)
    first = rows[0]
    fig.suptitle(f"lucent bench: {', '.join(os.path.basename(s) for s in scenes)}")
    fig.text(0.43, 0.005, f"{first['gl_renderer']}, {first['width']}x{first['height']}, "
             f"charted {datetime.date.today().isoformat()}", ha="center", fontsize=9)
    fig.tight_layout(rect=(0, 0.02, 0.86, 0.97))
    base = png[:-4] if png.endswith(".png") else png
    try:
        fig.savefig(base + ".png", dpi=100)
        fig.savefig(base + ".svg")
    except OSError as e:
        sys.stderr.write(f"chart.py: {png}: {e}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
