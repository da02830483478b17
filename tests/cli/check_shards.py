#!/usr/bin/python3
"""bench_exploration --shard: the merged shards give the database rows of one process running everything.

    check_shards.py BENCH_EXPLORATION SCRIPTS_DIR WORK_DIR

Runs a tiny sweep (map1, nearest and maxent, seeds 1-2) once whole and once as shards 1/2 and 2/2, merges the shards'
logs with scripts/merge_benchmark_logs.py, loads both with scripts/ompl_benchmark_db.sh (Debian's
ompl_benchmark_statistics) and compares: the experiment row (apart from date, host, CPU and total time), the planner
configurations, and every run's columns apart from the measured times (time, mission, compute, mapping and wall time:
the mission time counts the measured computation). The strategies plan on the grid without CEM, whose wall-clock cap
could make a loaded machine's runs differ. Exit 0 when they agree, 1 with the difference otherwise.
"""

import os
import shutil
import sqlite3
import subprocess
import sys

MEASURED = {"id", "experimentid", "plannerid", "time", "mission_time", "compute_time", "mapping_time", "wall_time"}
MACHINE = {"id", "totaltime", "hostname", "cpuinfo", "date"}


def fail(why):
    sys.stderr.write("check_shards: %s\n" % why)
    sys.exit(1)


def load(db):
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    exps = [{k: r[k] for k in r.keys() if k not in MACHINE} for r in con.execute("SELECT * FROM experiments")]
    configs = sorted((r["name"], r["settings"]) for r in con.execute("SELECT name, settings FROM plannerConfigs"))
    runs = {}
    for r in con.execute("SELECT r.*, p.name AS planner_name FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"):
        key = (r["planner_name"], r["seed"])
        if key in runs:
            fail("%s: two runs of %s seed %s" % (db, key[0], key[1]))
        progress = con.execute("SELECT count(*) FROM progress WHERE runid = ?", (r["id"],)).fetchone()[0]
        runs[key] = ({k: r[k] for k in r.keys() if k not in MEASURED}, progress)
    con.close()
    return exps, configs, runs


def main(argv):
    if len(argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    bench, scripts, work = argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    sweep = ["--maps", "map1", "--seeds", "2", "--strategies", "nearest,maxent", "--quiet"]
    whole, shards, merged = (os.path.join(work, d) for d in ("whole", "shards", "merged"))
    subprocess.run([bench] + sweep + ["--ompl-log", whole], check=True, stdout=subprocess.DEVNULL)
    for i in (1, 2):
        subprocess.run([bench] + sweep + ["--shard", "%d/2" % i, "--ompl-log", shards], check=True,
                       stdout=subprocess.DEVNULL)
    logs = sorted(os.listdir(shards))
    if logs != ["map1.shard1of2.log", "map1.shard2of2.log"]:
        fail("shard logs: %s" % logs)
    subprocess.run(["/usr/bin/python3", os.path.join(scripts, "merge_benchmark_logs.py"), merged] +
                   [os.path.join(shards, f) for f in logs], check=True, stdout=subprocess.DEVNULL)
    dbs = []
    for d in (whole, merged):
        db = d + ".db"
        subprocess.run(["bash", os.path.join(scripts, "ompl_benchmark_db.sh"), d, db, "--no-plots"], check=True,
                       stdout=subprocess.DEVNULL)
        dbs.append(load(db))
    (e1, c1, r1), (e2, c2, r2) = dbs
    if len(e1) != 1 or e1 != e2:
        fail("experiments differ:\n  whole  %s\n  merged %s" % (e1, e2))
    if c1 != c2:
        fail("planner configurations differ:\n  whole  %s\n  merged %s" % (c1, c2))
    if sorted(r1) != sorted(r2) or len(r1) != 4:
        fail("runs differ: whole %s, merged %s" % (sorted(r1), sorted(r2)))
    for key in r1:
        if r1[key][0] != r2[key][0]:
            diff = {k: (r1[key][0][k], r2[key][0].get(k)) for k in r1[key][0] if r1[key][0][k] != r2[key][0].get(k)}
            fail("%s seed %s differs: %s" % (key[0], key[1], diff))
        if r1[key][1] == 0 or r2[key][1] == 0:
            fail("%s seed %s: no progress rows (whole %d, merged %d)" % (key[0], key[1], r1[key][1], r2[key][1]))
    print("check_shards: %d runs, 2 shards merged = one process (apart from measured times)" % len(r1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
