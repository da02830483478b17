#!/usr/bin/python3
"""bench_exploration --ompl-log through Debian's ompl_benchmark_statistics: the database holds what the runs did.

    check_exploration_log.py BENCH_EXPLORATION OMPL_BENCHMARK_DB_SH WORK_DIR

Runs a tiny sweep (map1, nearest and srm, seed 1), loads its log with scripts/ompl_benchmark_db.sh (which runs
ompl_benchmark_statistics) and checks the rows against the sweep's own CSV: one experiment with the map's
properties, one planner per strategy with its options, one run per exploration with the CSV's path length, mission
time, coverage, decisions and stop reason, and progress rows (mission time strictly increasing, coverage ending at
the run's). Exit 0 when everything holds, 1 with the reason otherwise.
"""

import csv
import os
import shutil
import sqlite3
import subprocess
import sys


def fail(why):
    sys.stderr.write("check_exploration_log: %s\n" % why)
    sys.exit(1)


def close(a, b, tol=1e-9):
    return abs(float(a) - float(b)) <= tol * max(1.0, abs(float(a)), abs(float(b)))


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    bench, db_script, work = argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    logs, runs_csv, db = os.path.join(work, "logs"), os.path.join(work, "runs.csv"), os.path.join(work, "out.db")
    subprocess.run([bench, "--maps", "map1", "--seeds", "1", "--strategies", "nearest,srm", "--quiet",
                    "--ompl-log", logs, "--csv", runs_csv], check=True, stdout=subprocess.DEVNULL)
    if sorted(os.listdir(logs)) != ["map1.log"]:
        fail("expected exactly map1.log in %s, found %s" % (logs, os.listdir(logs)))
    summary = subprocess.run(["bash", db_script, logs, db, "--no-plots"], check=True, capture_output=True,
                             text=True).stdout
    if "explorations" not in summary or "srm" not in summary:
        fail("the summary has no exploration table:\n" + summary)

    with open(runs_csv) as f:
        expected = list(csv.DictReader(f))
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    exps = con.execute("SELECT * FROM experiments").fetchall()
    if len(exps) != 1:
        fail("%d experiments, expected 1" % len(exps))
    e = exps[0]
    if e["name"] != "map1_exploration" or e["map"] != "map1" or not e["rooms"] or e["rooms"] < 1:
        fail("experiment %s: map %s, rooms %s" % (e["name"], e["map"], e["rooms"]))
    if not (e["reachable_area"] > 0 and e["reference_path_length"] > 0 and e["runcount"] == 1):
        fail("experiment properties: reachable_area %s, reference_path_length %s, runcount %s" % (
            e["reachable_area"], e["reference_path_length"], e["runcount"]))
    enum = [r["description"] for r in con.execute(
        "SELECT description FROM enums WHERE name = 'stop_reason' ORDER BY value")]
    if not enum or enum[0] != "explored":
        fail("stop_reason enum: %s" % enum)

    rows = con.execute("SELECT r.*, p.name AS strategy, p.settings AS settings FROM runs r "
                       "JOIN plannerConfigs p ON r.plannerid = p.id").fetchall()
    if len(rows) != len(expected):
        fail("%d runs in the database, %d in the CSV" % (len(rows), len(expected)))
    for want in expected:
        got = [r for r in rows if r["strategy"] == want["strategy"] and str(r["seed"]) == want["seed"]]
        if len(got) != 1:
            fail("strategy %s seed %s: %d runs in the database" % (want["strategy"], want["seed"], len(got)))
        r = got[0]
        for column, field in (("path_length", "path_length_m"), ("mission_time", "mission_time_s"),
                              ("travel_time", "travel_time_s"), ("coverage", "coverage"), ("time", "mission_time_s")):
            if not close(r[column], want[field]):
                fail("%s seed %s: %s %s in the database, %s %s in the CSV" % (
                    want["strategy"], want["seed"], column, r[column], field, want[field]))
        if int(r["decisions"]) != int(want["decisions"]):
            fail("%s: decisions %s vs %s" % (want["strategy"], r["decisions"], want["decisions"]))
        if enum[int(r["stop_reason"])] != want["stop_reason"]:
            fail("%s: stop reason %s vs %s" % (want["strategy"], enum[int(r["stop_reason"])], want["stop_reason"]))
        if bool(r["solved"]) != (want["finished"] == "true"):
            fail("%s: solved %s vs finished %s" % (want["strategy"], r["solved"], want["finished"]))
        if "strategy = %s" % want["strategy"] not in r["settings"] or "planner = %s" % want["planner"] not in r["settings"]:
            fail("%s: settings %r" % (want["strategy"], r["settings"]))
        progress = con.execute("SELECT time, coverage, entropy, path_length FROM progress WHERE runid = ? "
                               "ORDER BY rowid", (r["id"],)).fetchall()
        if len(progress) < 10:
            fail("%s: %d progress rows" % (want["strategy"], len(progress)))
        times = [p["time"] for p in progress]
        if any(b <= a for a, b in zip(times, times[1:])):
            fail("%s: progress times not strictly increasing" % want["strategy"])
        if not close(progress[-1]["coverage"], r["coverage"]) or progress[-1]["time"] > r["mission_time"] + 1e-9:
            fail("%s: last progress sample (t %s, coverage %s) vs the run (t %s, coverage %s)" % (
                want["strategy"], progress[-1]["time"], progress[-1]["coverage"], r["mission_time"], r["coverage"]))
        if not all(0.0 <= p["coverage"] <= 1.0 for p in progress):
            fail("%s: coverage outside [0, 1] in the progress rows" % want["strategy"])
    con.close()
    print("check_exploration_log: %d runs, experiment %s, planners %s: database matches the CSV" % (
        len(rows), e["name"], ", ".join(sorted({r["strategy"] for r in rows}))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
