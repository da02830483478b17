#!/usr/bin/python3
"""Summary of an OMPL benchmark database written by scripts/ompl_benchmark_db.sh from srm_ompl_benchmark's logs
(planner runs) and bench_exploration's --ompl-log logs (explorations).

    /usr/bin/python3 scripts/ompl_benchmark_summary.py OUT.db

One table per objective mode (experiments named MAP_qN_MODE; "first": every planner stops at its first solution,
"anytime": until the cost threshold or the time limit), one row per map and planner, and an "all" row per planner:
runs, solved fraction, median Benchmark time, median planner time (inside solve()), median first-solution time,
median raw and simplified solution length of the solved runs, their median ratio to the query's grid reference
length, the fraction of runs that reached the cost threshold (anytime) and the fraction of solved runs whose raw path
has samples in collision with the ground-truth map. Times in milliseconds, lengths in metres.
Explorations (runs with a coverage) get their own table, one row per map and strategy: runs, the fraction that ended
"explored", median path length [m], mission time [s], coverage and path / reference tour. Standard library only.
"""

import re
import sqlite3
import statistics
import sys


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def fmt(v, spec):
    return ("{:" + spec + "}").format(v) if v is not None else "-"


def print_explorations(rows):
    """One row per (map, strategy): runs, explored fraction, medians of path, mission time, coverage, path/ref."""
    groups, order = {}, []
    for map_name, strategy, path, mission, coverage, ratio, stop in rows:
        key = (map_name, strategy)
        if key not in groups:
            groups[key] = []
            order.append(key)
        groups[key].append((path, mission, coverage, ratio, stop))
    print("\nexplorations (median over the runs)")
    print("%-24s %-18s %5s %8s %9s %10s %9s %9s" % ("map", "strategy", "runs", "explored", "path[m]", "mission[s]",
                                                  "coverage", "path/ref"))
    for key in order:
        runs = groups[key]
        explored = sum(1 for r in runs if r[4] == 0) / len(runs)  # stop_reason 0 = explored
        print("%-24s %-18s %5d %8.2f %9s %10s %9s %9s" % (
            key[0], key[1], len(runs), explored, fmt(median([r[0] for r in runs]), ".1f"),
            fmt(median([r[1] for r in runs]), ".1f"), fmt(median([r[2] for r in runs]), ".4f"),
            fmt(median([r[3] for r in runs]), ".2f")))


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: %s OUT.db\n" % argv[0])
        return 2
    try:
        con = sqlite3.connect("file:%s?mode=ro" % argv[1], uri=True)
        con.execute("SELECT count(*) FROM runs").fetchone()
    except sqlite3.Error as e:
        sys.stderr.write("%s: cannot read %s: %s\n" % (argv[0], argv[1], e))
        return 1

    run_cols = {r[1] for r in con.execute("PRAGMA table_info(runs)")}
    exp_cols = {r[1] for r in con.execute("PRAGMA table_info(experiments)")}

    def col(table_cols, name, alias):
        return "%s.%s" % (alias, name) if name in table_cols else "NULL"

    wanted = [
        ("time", "r"), ("solved", "r"), ("solution_length", "r"), ("simplified_solution_length", "r"),
        ("planner_time", "r"), ("first_solution_time", "r"), ("reached_threshold", "r"),
        ("raw_solution_invalid_samples", "r"),
    ]
    sql = ("SELECT e.name, %s, %s, p.name, %s FROM runs r JOIN experiments e ON r.experimentid = e.id "
           "JOIN plannerConfigs p ON r.plannerid = p.id" % (
               col(exp_cols, "map", "e"), col(exp_cols, "reference_length", "e"),
               ", ".join(col(run_cols, n, a) for n, a in wanted)))
    explorations = []
    if "coverage" in run_cols:
        explorations = con.execute(
            "SELECT %s, p.name, r.path_length, r.mission_time, r.coverage, %s, r.stop_reason FROM runs r "
            "JOIN experiments e ON r.experimentid = e.id JOIN plannerConfigs p ON r.plannerid = p.id "
            "WHERE r.coverage IS NOT NULL ORDER BY e.id, p.id" % (
                col(exp_cols, "map", "e") if "map" in exp_cols else "e.name",
                col(run_cols, "path_over_reference", "r"))).fetchall()
        sql += " WHERE r.coverage IS NULL"  # the planner runs
    rows = con.execute(sql).fetchall()
    con.close()
    if explorations:
        print_explorations(explorations)
        if not rows:
            return 0
    if not rows:
        sys.stderr.write("%s: no runs in %s\n" % (argv[0], argv[1]))
        return 1

    # group[(mode, map, planner)] -> list of run dicts
    groups = {}
    order = []
    for exp_name, map_name, ref, planner, *values in rows:
        run = dict(zip([n for n, _ in wanted], values))
        run["reference"] = ref
        m = re.match(r"^(.*)_q\d+_(\w+)$", exp_name)
        mode = m.group(2) if m else "-"
        map_name = map_name or (m.group(1) if m else exp_name)
        planner = planner.replace("geometric_", "")
        for key in ((mode, map_name, planner), (mode, "all", planner)):
            if key not in groups:
                groups[key] = []
                order.append(key)
            groups[key].append(run)

    planner_order = ["SRM", "SRM-standalone", "RRTConnect", "RRTstar", "PRMstar", "LazyPRMstar", "BITstar"]

    def sort_key(key):
        mode, map_name, planner = key
        return (mode != "first", mode, map_name == "all", map_name,
                planner_order.index(planner) if planner in planner_order else len(planner_order), planner)

    header = ("%-6s %-15s %5s %6s %9s %9s %9s %7s %7s %6s %6s %6s" %
              ("map", "planner", "runs", "solved", "time", "plan.time", "1st time", "length", "simpl.", "ratio",
               "thresh", "coll."))
    maps_per_mode = {}
    for mode, map_name, _ in groups:
        if map_name != "all":
            maps_per_mode.setdefault(mode, set()).add(map_name)
    current_mode = None
    for key in sorted(groups, key=sort_key):
        mode, map_name, planner = key
        if map_name == "all" and len(maps_per_mode.get(mode, ())) < 2:
            continue
        runs = groups[key]
        if mode != current_mode:
            current_mode = mode
            what = {"first": "cost threshold +inf: every planner stops at its first solution; time = time to it",
                    "anytime": "cost threshold = factor x grid reference length; time = to the threshold or the limit"}
            print("\nmode %s (%s)" % (mode, what.get(mode, "?")))
            print(header)
        solved = [r for r in runs if r["solved"] == 1]
        n = len(runs)
        t = median([r["time"] * 1e3 if r["time"] is not None else None for r in runs])
        pt = median([r["planner_time"] * 1e3 if r["planner_time"] is not None else None for r in runs])
        ft = median([r["first_solution_time"] * 1e3 if r["first_solution_time"] is not None else None
                     for r in solved])
        length = median([r["solution_length"] for r in solved])
        simpl = median([r["simplified_solution_length"] for r in solved])
        ratio = median([r["solution_length"] / r["reference"] for r in solved
                        if r["solution_length"] is not None and r["reference"]])
        reached = [r["reached_threshold"] for r in runs if r["reached_threshold"] is not None]
        thresh = sum(reached) / len(reached) if reached else None
        checked = [r["raw_solution_invalid_samples"] for r in solved if r["raw_solution_invalid_samples"] is not None]
        coll = sum(1 for c in checked if c > 0) / len(checked) if checked else None
        print("%-6s %-15s %5d %6s %9s %9s %9s %7s %7s %6s %6s %6s" % (
            map_name, planner, n, fmt(len(solved) / n if n else None, ".2f"), fmt(t, ".3g"), fmt(pt, ".3g"),
            fmt(ft, ".3g"), fmt(length, ".2f"), fmt(simpl, ".2f"), fmt(ratio, ".3f"), fmt(thresh, ".2f"),
            fmt(coll, ".2f")))
    print("\ntime: Benchmark's solve() wall time [ms] (median of all runs); plan.time: inside solve() only; 1st time: "
          "first exact solution [ms] (solved runs, when known); length / simpl.: raw / simplified solution length [m] "
          "(solved runs); ratio: raw length / grid reference length; thresh: fraction of runs that reached the cost "
          "threshold; coll.: fraction of solved runs whose raw path hits the ground truth (Unknown cells were free "
          "to the planners)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
