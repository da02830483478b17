#!/usr/bin/python3
"""Run a bench_exploration sweep as shards on a Dask cluster, retry failed shards, merge their results.

    /usr/bin/python3 scripts/sweep.py OUT_DIR --shards N [--workers K | --scheduler ADDRESS] [--retries R]
                                      [--bench PATH] [--no-db] -- BENCH_EXPLORATION_OPTIONS...

Each shard i of N is one task: `bench_exploration OPTIONS --shard i/N --ompl-log OUT_DIR/shards --csv
OUT_DIR/shards/shard-i-of-N.csv --quiet` (bench_exploration's --shard runs every N-th run of the map x seed x
strategy grid). Without --scheduler the tasks run on a local cluster of K single-threaded workers (Debian's
python3-distributed; K defaults to 2); with it, on the cluster whose scheduler listens there (every worker must see
OUT_DIR and the program at the same paths). A shard that fails is run again up to R times (default 2). When all
have finished: OUT_DIR/logs/*.log (scripts/merge_benchmark_logs.py), OUT_DIR/runs.csv (the shards' rows, one
header) and, unless --no-db, OUT_DIR/explore.db (scripts/ompl_benchmark_db.sh, which prints the exploration table).
Exit status 0; 1 when a shard failed every try (its command and the end of its stderr are printed) or the merge
failed; 2 for bad arguments.
"""

import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run_shard(bench, options, out_dir, i, n):
    """One shard, as a Dask task: raises with the command and the end of stderr when it fails."""
    shards = os.path.join(out_dir, "shards")
    os.makedirs(shards, exist_ok=True)
    cmd = [bench] + options + ["--shard", "%d/%d" % (i, n), "--ompl-log", shards, "--csv",
                               os.path.join(shards, "shard-%d-of-%d.csv" % (i, n)), "--quiet"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("shard %d/%d failed (exit %d): %s\n%s" % (i, n, p.returncode, " ".join(cmd),
                                                                  p.stderr[-2000:]))
    return i


def merge_csv(paths, out):
    header, rows = None, []
    for path in paths:
        with open(path) as f:
            lines = f.read().splitlines()
        if not lines:
            continue
        if header is None:
            header = lines[0]
        elif lines[0] != header:
            raise RuntimeError("%s: its CSV header differs from the other shards'" % path)
        rows += lines[1:]
    tmp = out + ".tmp%d" % os.getpid()
    with open(tmp, "w") as f:
        f.write("\n".join([header or ""] + rows) + "\n")
    os.replace(tmp, out)
    return len(rows)


def main(argv):
    if "--" in argv:
        k = argv.index("--")
        ours, options = argv[1:k], argv[k + 1:]
    else:
        ours, options = argv[1:], []
    parser = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("out_dir")
    parser.add_argument("--shards", type=int, required=True)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler")
    parser.add_argument("--retries", type=int, default=2)
    parser.add_argument("--bench", default=os.path.join(HERE, "..", "build", "bin", "bench_exploration"))
    parser.add_argument("--no-db", action="store_true")
    args = parser.parse_args(ours)
    if args.shards < 1 or args.workers < 1 or args.retries < 0:
        parser.error("--shards and --workers must be >= 1, --retries >= 0")
    if any(o in ("--shard", "--ompl-log", "--csv") for o in options):
        parser.error("the sweep sets --shard, --ompl-log and --csv of each shard itself")
    if not os.access(args.bench, os.X_OK):
        parser.error("--bench: %s is not an executable (build first: bash scripts/build.sh)" % args.bench)
    out_dir = os.path.abspath(args.out_dir)
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        parser.error("%s is not a folder" % out_dir)
    os.makedirs(out_dir, exist_ok=True)
    bench = os.path.abspath(args.bench)

    from distributed import Client, LocalCluster

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=False,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(run_shard, [bench] * args.shards, [options] * args.shards, [out_dir] * args.shards,
                             range(1, args.shards + 1), [args.shards] * args.shards, retries=args.retries, pure=False)
        failed = []
        for f in futures:
            try:
                i = f.result()
                sys.stderr.write("sweep: shard %d/%d done\n" % (i, args.shards))
            except Exception as e:  # noqa: BLE001  (the task's own error, reported whole)
                failed.append(str(e))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if failed:
        sys.stderr.write("sweep: %d of %d shards failed after %d retries:\n%s\n" % (
            len(failed), args.shards, args.retries, "\n".join(failed)))
        return 1

    shards = os.path.join(out_dir, "shards")
    n = args.shards
    logs = sorted(os.path.join(shards, f) for f in os.listdir(shards)
                  if any(f.endswith(".shard%dof%d.log" % (i, n)) for i in range(1, n + 1)))
    csvs = [os.path.join(shards, "shard-%d-of-%d.csv" % (i, n)) for i in range(1, n + 1)]
    try:
        runs = merge_csv(csvs, os.path.join(out_dir, "runs.csv"))
        if logs:
            subprocess.run(["/usr/bin/python3", os.path.join(HERE, "merge_benchmark_logs.py"),
                            os.path.join(out_dir, "logs")] + logs, check=True, stdout=subprocess.DEVNULL)
        if logs and not args.no_db:
            subprocess.run(["bash", os.path.join(HERE, "ompl_benchmark_db.sh"), os.path.join(out_dir, "logs"),
                            os.path.join(out_dir, "explore.db"), "--no-plots"], check=True)
    except (OSError, RuntimeError, subprocess.CalledProcessError) as e:
        sys.stderr.write("sweep: merging failed: %s\n" % e)
        return 1
    print("sweep: %d shards, %d runs -> %s" % (n, runs, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
