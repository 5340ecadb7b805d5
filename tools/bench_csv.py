"""Reading a `lucent bench` CSV, shared by chart.py and bench_summary.py."""
import csv


def load(path):
    """The rows, with numbers parsed: ratio (frame / unlit), err (p99.9
    levels), ms (frame time), frags (fragments shaded). Raises OSError,
    KeyError or ValueError on a file that is not a bench CSV."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["ratio"] = float(r["ratio_unlit"])
        r["err"] = int(r["p999_err"])
        r["ms"] = float(r["frame_ms"])
        r["frags"] = float(r["fragments_shaded"])
    return rows


def pareto(items, x, y):
    """The items not beaten on both x and y (smaller is better), by x."""
    front, best = [], float("inf")
    for it in sorted(items, key=lambda it: (x(it), y(it))):
        if y(it) < best:
            front.append(it)
            best = y(it)
    return front
