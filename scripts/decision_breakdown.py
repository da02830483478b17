#!/usr/bin/env python3
"""Where an exploration's metres go: a per-decision breakdown of `srm explore` outputs.

Usage:
    scripts/decision_breakdown.py RUN_DIR [RUN_DIR ...] [--transit-bits-per-m B] [--decisions]

Each RUN_DIR is an `srm explore --out` folder (metrics.json, decisions.csv, timeseries.csv). For every run, and pooled
per strategy over all runs given, it prints:

- per kind of decision (the strategy's reason: "room" is the srm strategy's Case 1, "connection" its Case 2; other
  strategies give their own): decisions, metres driven, share of the path, entropy removed [kbit], metres per kbit,
  and how the decisions ended (arrived / blocked / target_explored / new_room / time_limit);
- transit metres: the part of the path driven while the scans removed less than B bits per metre (default 200, about
  half a square metre of newly known map per metre at 0.05 m/cell): driving through known space, to a goal or back.

Only the standard library is needed. Exit code 2 on a folder that is not an exploration output.
"""

import argparse
import collections
import csv
import json
import os
import statistics
import sys

OUTCOMES = ("arrived", "blocked", "target_explored", "new_room", "time_limit", "no_path")


class RunError(Exception):
    pass


def kind_of(reason):
    """The decision's kind from the strategy's reason text (first word, before any ';' or space)."""
    word = reason.strip().split(" ")[0].split(";")[0]
    return word or "(none)"


def read_csv(path, required):
    if not os.path.isfile(path):
        raise RunError("%s: missing" % path)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    header = rows[0].keys() if rows else []
    missing = [c for c in required if rows and c not in header]
    if missing:
        raise RunError("%s: no column %s (written by an older srm?)" % (path, ", ".join(missing)))
    return rows


def load_run(folder, transit_bits_per_m):
    metrics_path = os.path.join(folder, "metrics.json")
    if not os.path.isfile(metrics_path):
        raise RunError("%s: not an `srm explore` output (no metrics.json)" % folder)
    with open(metrics_path) as f:
        metrics = json.load(f)
    decisions = read_csv(os.path.join(folder, "decisions.csv"), ("reason", "outcome", "driven_m", "entropy_reduced_bits"))
    series = read_csv(os.path.join(folder, "timeseries.csv"), ("path_length_m", "entropy_bits"))
    transit = 0.0
    for a, b in zip(series, series[1:]):
        dl = float(b["path_length_m"]) - float(a["path_length_m"])
        dh = float(a["entropy_bits"]) - float(b["entropy_bits"])
        if dl > 1e-9 and dh < transit_bits_per_m * dl:
            transit += dl
    return {"folder": folder, "metrics": metrics, "decisions": decisions, "transit": transit}


def table(runs):
    """Rows per kind: decisions, metres, kbit, outcome counts, summed over runs."""
    rows = collections.OrderedDict()
    for run in runs:
        for d in run["decisions"]:
            r = rows.setdefault(kind_of(d["reason"]), {"n": 0, "m": 0.0, "bits": 0.0, "out": collections.Counter()})
            r["n"] += 1
            r["m"] += float(d["driven_m"] or 0.0)
            r["bits"] += float(d["entropy_reduced_bits"] or 0.0)
            r["out"][d["outcome"]] += 1
    return rows


def print_table(title, runs, out):
    path = sum(r["metrics"]["path_length_m"] for r in runs)
    transit = sum(r["transit"] for r in runs)
    out.write("%s\n" % title)
    out.write("  %-14s %5s %9s %6s %9s %8s   %s\n" % ("kind", "dec", "driven_m", "share", "kbit", "m/kbit",
                                                      " ".join(o[:8] for o in OUTCOMES)))
    for kind, r in table(runs).items():
        per = r["m"] / (r["bits"] / 1000.0) if r["bits"] > 0 else float("inf")
        out.write("  %-14s %5d %9.1f %5.0f%% %9.1f %8.2f   %s\n" % (
            kind[:14], r["n"], r["m"], 100.0 * r["m"] / path if path > 0 else 0.0, r["bits"] / 1000.0, per,
            " ".join("%8d" % r["out"][o] for o in OUTCOMES)))
    out.write("  path %.1f m, transit %.1f m (%.0f%%)\n" % (path, transit, 100.0 * transit / path if path > 0 else 0.0))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="srm explore --out folders")
    parser.add_argument("--transit-bits-per-m", type=float, default=200.0,
                        help="below this entropy removed per metre, a stretch of path counts as transit (default 200)")
    parser.add_argument("--decisions", action="store_true", help="also list every decision of every run")
    args = parser.parse_args(argv)
    try:
        runs = [load_run(f, args.transit_bits_per_m) for f in args.runs]
    except (RunError, ValueError, KeyError, json.JSONDecodeError) as e:
        sys.stderr.write("decision_breakdown: %s\n" % e)
        return 2
    out = sys.stdout
    by_strategy = collections.OrderedDict()
    for run in runs:
        m = run["metrics"]
        title = "%s: %s/%s on %s, seed %s: path %.1f m, %d decisions, %s" % (
            run["folder"], m["strategy"], m["planner"], m["map"], m["seed"], m["path_length_m"],
            len(run["decisions"]), m["stop_reason"])
        print_table(title, [run], out)
        if args.decisions:
            for i, d in enumerate(run["decisions"]):
                out.write("    #%-3d t %7.1f  %6.2f m %8.0f bit  %-15s %s\n" % (
                    i, float(d["mission_time_s"]), float(d["driven_m"]), float(d["entropy_reduced_bits"]),
                    d["outcome"], d["reason"][:70]))
        by_strategy.setdefault("%s/%s on %s" % (m["strategy"], m["planner"], m["map"]), []).append(run)
    for key, group in by_strategy.items():
        if len(group) > 1:
            paths = [r["metrics"]["path_length_m"] for r in group]
            print_table("pooled %s, %d runs: median path %.1f m (min %.1f, max %.1f)" % (
                key, len(group), statistics.median(paths), min(paths), max(paths)), group, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
