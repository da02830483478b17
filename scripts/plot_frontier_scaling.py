#!/usr/bin/python3
# SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
"""Scaling of frontier detection with the map: per-call detection time against explored area (log-log), one colour
per detector, one marker per map, from one or more CSVs of bench_frontiers (--csv; the explored_area_m2 column).
Prints a Markdown table: per map, the median time per call over the last 5 samples of its tour per detector, and
SRM's end-of-tour time relative to the first map given.

usage: scripts/plot_frontier_scaling.py OUT.png FRONTIERS.csv [FRONTIERS.csv ...]
"""

import csv
import statistics
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = OrderedDict(
    [
        ("srm", ("SRM, Alg. 2 with pruning", "tab:green")),
        ("srm-unpruned", ("SRM, no pruning", "tab:red")),
        ("wfd", ("WFD", "tab:blue")),
        ("naive", ("naive scan", "tab:gray")),
    ]
)
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]


def read(paths):
    data = OrderedDict()  # map -> detector -> list of (area, ms)
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                if "explored_area_m2" not in row:
                    raise SystemExit("%s: no explored_area_m2 column (rerun bench_frontiers)" % path)
                det = row["detector"]
                if det not in STYLE:
                    continue
                data.setdefault(row["map"], defaultdict(list))[det].append(
                    (float(row["explored_area_m2"]), max(float(row["time_ms"]), 1e-4))
                )
    return data


def end_median(points, w=5):
    return statistics.median(ms for _, ms in points[-w:]) if points else float("nan")


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    data = read(argv[2:])
    if not data:
        sys.stderr.write("%s: no rows\n" % argv[0])
        return 1
    fig, ax = plt.subplots(figsize=(7.2, 5.0))
    for m, (name, dets) in enumerate(data.items()):
        for det, (label, color) in STYLE.items():
            pts = dets.get(det)
            if not pts:
                continue
            ax.plot(
                [a for a, _ in pts],
                [t for _, t in pts],
                MARKERS[m % len(MARKERS)],
                color=color,
                markersize=2.5,
                alpha=0.55,
                label="%s, %s" % (label, name),
            )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("explored area (known free cells) [m$^2$]")
    ax.set_ylabel("detection time per call [ms]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="upper left", framealpha=0.85, ncol=2)
    ax.set_title("Frontier detection along the scripted tours: time per call vs explored area", fontsize=9)
    fig.tight_layout()
    fig.savefig(argv[1], dpi=120)
    print("wrote", argv[1])

    first = next(iter(data.values()))
    srm0 = end_median(first.get("srm", []))
    print()
    print("| map | explored at the end [m²] | " + " | ".join(STYLE) + " | srm end / first map's |")
    print("|---" * (len(STYLE) + 3) + "|")
    for name, dets in data.items():
        area = max((a for pts in dets.values() for a, _ in pts), default=float("nan"))
        cells = ["%.2f" % end_median(dets[d]) if dets.get(d) else "–" for d in STYLE]
        ratio = end_median(dets.get("srm", [])) / srm0 if srm0 == srm0 and dets.get("srm") else float("nan")
        print("| %s | %.0f | %s | %.2f |" % (name, area, " | ".join(cells), ratio))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
