#!/usr/bin/python3
# SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
"""Plot the CSV of bench_frontiers like the paper's Fig. 6: frontier detection time per call against tour time,
one line per detector, one panel per map, log-scale y.

usage: scripts/plot_frontiers.py FRONTIERS.csv OUT.png
"""

import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "srm": ("SRM, pruning (TrackGrid)", "tab:green", "-"),
    "srm-notified": ("SRM, pruning (Notified by the scans)", "tab:cyan", "--"),
    "srm-never": ("SRM, pruning (Never, paper's rule)", "tab:olive", ":"),
    "srm-trackgrid": ("SRM, pruning (TrackGrid)", "tab:green", "-"),  # older CSVs
    "srm-unpruned": ("SRM, no pruning", "tab:red", "-"),
    "wfd": ("WFD", "tab:blue", "-"),
    "naive": ("naive scan", "tab:gray", ":"),
}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    data = defaultdict(lambda: defaultdict(lambda: ([], [])))  # map -> detector -> (t, ms)
    vertices = defaultdict(lambda: ([], []))
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["tour_time_s"])
            xs, ys = data[row["map"]][row["detector"]]
            xs.append(t)
            ys.append(max(float(row["time_ms"]), 1e-4))
            if row["detector"] == "naive":
                vertices[row["map"]][0].append(t)
                vertices[row["map"]][1].append(int(row["vertices"]))
    if not data:
        sys.stderr.write("%s: no rows in %s\n" % (argv[0], argv[1]))
        return 1
    maps = sorted(data)
    fig, axes = plt.subplots(1, len(maps), figsize=(max(6.4, 4.6 * len(maps)), 4.6), squeeze=False)
    for ax, name in zip(axes[0], maps):
        for det, (label, color, ls) in STYLE.items():
            if det in data[name]:
                xs, ys = data[name][det]
                ax.plot(xs, ys, ls, color=color, label=label, linewidth=1.4)
        ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel("tour time [s] (0.5 m/s)")
        ax.grid(True, which="both", alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(vertices[name][0], vertices[name][1], color="black", alpha=0.25, linewidth=1.0)
        ax2.set_ylabel("road-map vertices (faint)", color="0.5")
        ax2.tick_params(axis="y", colors="0.5")
    axes[0][0].set_ylabel("detection time per call [ms]")
    axes[0][0].legend(fontsize=7, loc="upper left", framealpha=0.85)
    fig.suptitle("Frontier detection along the scripted tour\n(0.05 m cells, 8 m scope, one call per bench_frontiers sample)", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    print("wrote", argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
