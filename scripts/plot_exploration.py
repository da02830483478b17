#!/usr/bin/python3
# SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
"""Plot exploration time series like the paper's Fig. 8: coverage and map entropy against mission time, one curve
per strategy, on one map.

usage: scripts/plot_exploration.py CSV_OR_DIR [CSV_OR_DIR ...] OUT.png [--title TEXT]

Inputs:
  DIR        the output folder of `srm compare --out DIR` (DIR/<strategy>_seed<k>/timeseries.csv, with the run's
             metrics.json next to it) or of `srm explore --out DIR` (DIR/timeseries.csv)
  FILE.csv   one run's timeseries.csv (the strategy is taken from the metrics.json next to it, else the folder name)

Each timeseries.csv has the columns mission_time_s, travel_time_s, path_length_m, entropy_bits, explored_area_m2,
coverage. With several seeds of a strategy the curve is the median over the seeds on a common time axis (a run
that has ended keeps its final value) and the band spans min..max; a marker shows where each run ended. Entropy is
drawn in kbit (H(M_o) of the whole grid: the unknown cells outside the building's reachable space keep it
above zero at the end).
"""

import argparse
import csv
import json
import os
import sys
from collections import defaultdict

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "srm": ("SRM (ours)", "tab:red"),
    "nearest": ("Nearest frontier", "tab:blue"),
    "maxent": ("Max entropy", "tab:green"),
    "combined": ("Combined ($\\gamma_1 I - \\gamma_2 c$)", "tab:purple"),
}
ORDER = ["srm", "nearest", "maxent", "combined"]


class InputError(Exception):
    pass


def read_series(path):
    cols = defaultdict(list)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        need = {"mission_time_s", "entropy_bits", "coverage"}
        if reader.fieldnames is None or not need.issubset(reader.fieldnames):
            raise InputError(f"{path}: not a timeseries.csv (needs the columns {', '.join(sorted(need))})")
        for row in reader:
            for k in ("mission_time_s", "entropy_bits", "coverage", "path_length_m"):
                if k in row:
                    cols[k].append(float(row[k]))
    if not cols["mission_time_s"]:
        raise InputError(f"{path}: no samples")
    return {k: np.asarray(v) for k, v in cols.items()}


def run_info(series_path):
    """(strategy, seed, map) of one timeseries.csv, from its metrics.json, else from its folder name."""
    folder = os.path.dirname(os.path.abspath(series_path))
    metrics = os.path.join(folder, "metrics.json")
    if os.path.exists(metrics):
        with open(metrics) as f:
            m = json.load(f)
        return str(m.get("strategy", "?")), str(m.get("seed", "?")), str(m.get("map", "?"))
    name = os.path.basename(folder)
    if "_seed" in name:
        s, k = name.rsplit("_seed", 1)
        return s, k, "?"
    return name, "?", "?"


def collect(inputs):
    files = []
    for p in inputs:
        if os.path.isdir(p):
            found = []
            if os.path.exists(os.path.join(p, "timeseries.csv")):
                found.append(os.path.join(p, "timeseries.csv"))
            for entry in sorted(os.listdir(p)):
                f = os.path.join(p, entry, "timeseries.csv")
                if os.path.isfile(f):
                    found.append(f)
            if not found:
                raise InputError(f"{p}: no timeseries.csv in it nor in its sub-folders")
            files += found
        elif os.path.isfile(p):
            files.append(p)
        else:
            raise InputError(f"{p}: no such file or folder")
    runs = defaultdict(list)  # strategy -> [(seed, series)]
    maps = set()
    for f in files:
        strategy, seed, name = run_info(f)
        runs[strategy].append((seed, read_series(f)))
        maps.add(name)
    return runs, maps


def on_grid(t_grid, t, y):
    """y(t) sampled on t_grid; before the first sample the first value, after the last the last (the run ended)."""
    return np.interp(t_grid, t, y, left=y[0], right=y[-1])


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("inputs", nargs="+", metavar="CSV_OR_DIR")
    ap.add_argument("out", metavar="OUT.png")
    ap.add_argument("--title", default=None)
    args = ap.parse_args(argv[1:])
    try:
        runs, maps = collect(args.inputs)
    except (InputError, OSError, ValueError, json.JSONDecodeError) as e:
        sys.stderr.write(f"plot_exploration.py: {e}\n")
        return 1
    known = [s for s in ORDER if s in runs] + sorted(s for s in runs if s not in ORDER)
    t_end = max(float(r["mission_time_s"][-1]) for rs in runs.values() for _, r in rs)
    t_grid = np.linspace(0.0, t_end, 600)

    fig, (ax_c, ax_h) = plt.subplots(1, 2, figsize=(11, 4.2))
    for s in known:
        label, color = STYLE.get(s, (s, None))
        cov = np.array([on_grid(t_grid, r["mission_time_s"], 100.0 * r["coverage"]) for _, r in runs[s]])
        ent = np.array([on_grid(t_grid, r["mission_time_s"], 1e-3 * r["entropy_bits"]) for _, r in runs[s]])
        n = len(runs[s])
        tag = f"{label} (n={n})" if n > 1 else label
        for ax, y in ((ax_c, cov), (ax_h, ent)):
            med = np.median(y, axis=0)
            line, = ax.plot(t_grid, med, color=color, lw=1.8, label=tag)
            if n > 1:
                ax.fill_between(t_grid, y.min(axis=0), y.max(axis=0), color=line.get_color(), alpha=0.15, lw=0)
        for _, r in runs[s]:
            t = r["mission_time_s"][-1]
            ax_c.plot([t], [100.0 * r["coverage"][-1]], "o", color=color, ms=4)
            ax_h.plot([t], [1e-3 * r["entropy_bits"][-1]], "o", color=color, ms=4)

    ax_c.set_xlabel("mission time [s]")
    ax_c.set_ylabel("coverage [%] (reachable free area known)")
    ax_c.set_ylim(0, 102)
    ax_h.set_xlabel("mission time [s]")
    ax_h.set_ylabel("map entropy $H(M_o)$ [kbit]")
    for ax in (ax_c, ax_h):
        ax.set_xlim(0, t_end * 1.02)
        ax.grid(alpha=0.3)
    ax_c.legend(loc="lower right", fontsize=8)
    map_name = ", ".join(sorted(m for m in maps if m != "?")) or "map"
    seeds = max(len(v) for v in runs.values())
    title = args.title or (f"Exploration of {map_name}: coverage and entropy against mission time"
                           + (f" (median, band min-max over {seeds} seeds)" if seeds > 1 else "")
                           + "; o = end of a run")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        sys.stderr.write(f"plot_exploration.py: {out_dir}: no such folder\n")
        return 1
    tmp = args.out + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, args.out)
    print(f"{args.out}: {', '.join(f'{s} x{len(runs[s])}' for s in known)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
