#!/usr/bin/python3
"""Merge OMPL benchmark logs of one sweep's shards into one log per experiment.

    /usr/bin/python3 scripts/merge_benchmark_logs.py OUT_DIR LOG [LOG ...]

The shards of `bench_exploration --shard I/N --ompl-log DIR` write DIR/MAP.shardIofN.log, each with its share of
the runs. This joins the logs of the same experiment (the "Experiment NAME" line) into OUT_DIR/NAME.log: the header
of the first (the experiment properties and setup must agree, or nothing is written), the total time summed, each
planner's runs (and progress series) from every shard, sorted by their "seed INTEGER" property when they have one.
Loading the merged logs with ompl_benchmark_statistics (scripts/ompl_benchmark_db.sh) then gives the rows one process
running everything would have given, apart from wall-clock and machine columns. The format is OMPL 1.5.2's
(ompl::tools::Benchmark::saveResultsToStream). Files appear whole: written to a temporary name, then renamed.
Exit status 0; 1 when a log cannot be read or the shards disagree (the message names the file and line); 2 for bad
arguments. Standard library only.
"""

import os
import sys


class LogError(Exception):
    pass


def parse(path):
    """A log as a dict: header lines (before the planner count), experiment name and properties, setup, total
    time, and planners (name, common lines, property names, runs as value lists, progress names, progress lines)."""
    with open(path) as f:
        lines = f.read().split("\n")
    pos = [0]

    def line(what):
        if pos[0] >= len(lines):
            raise LogError("%s: ends before %s" % (path, what))
        pos[0] += 1
        return lines[pos[0] - 1]

    def count(what, suffix):
        text = line(what)
        words = text.split()
        if not words or not words[0].isdigit() or " ".join(words[1:]) not in suffix:
            raise LogError("%s:%d: expected '<n> %s', got %r" % (path, pos[0], suffix[0], text))
        return int(words[0])

    log = {"path": path, "header": []}
    # Header: everything up to the planner count; the experiment name, its properties and the total time noted.
    while True:
        text = line("the planner count")
        if text.endswith(" planners") and text.split()[0].isdigit() and len(text.split()) == 2:
            nplanners = int(text.split()[0])
            break
        log["header"].append(text)
        if text.startswith("Experiment "):
            log["name"] = text.split()[-1]
        elif text.endswith(" seconds spent to collect the data"):
            log["total_index"] = len(log["header"]) - 1
            log["total"] = float(text.split()[0])
    if "name" not in log or "total" not in log:
        raise LogError("%s: no 'Experiment' or '... seconds spent to collect the data' line" % path)
    log["planners"] = []
    for _ in range(nplanners):
        p = {"name": line("a planner name")}
        p["common"] = [line("a common property") for _ in range(count("common properties", ("common properties",)))]
        p["properties"] = [line("a run property") for _ in range(
            count("properties", ("properties for each run",)))]
        runs = []
        for _ in range(count("runs", ("runs",))):
            text = line("a run")
            values = text.split("; ")
            if len(values) != len(p["properties"]) + 1 or values[-1] != "":
                raise LogError("%s:%d: a run with %d values for %d properties" % (
                    path, pos[0], len(values) - 1, len(p["properties"])))
            runs.append(dict(zip(p["properties"], values[:-1])))
        p["runs"] = runs
        text = line("'.' or the progress properties")
        p["progress_names"], p["progress"] = [], []
        if text != ".":
            words = text.split()
            if not words or not words[0].isdigit() or " ".join(words[1:]) != "progress properties for each run":
                raise LogError("%s:%d: expected '.' or '<n> progress properties for each run', got %r" % (
                    path, pos[0], text))
            p["progress_names"] = [line("a progress property") for _ in range(int(words[0]))]
            nruns = count("progress runs", ("runs",))
            if nruns != len(runs):
                raise LogError("%s:%d: %d progress series for %d runs" % (path, pos[0], nruns, len(runs)))
            p["progress"] = [line("a progress series") for _ in range(nruns)]
            if line("'.'") != ".":
                raise LogError("%s:%d: expected '.'" % (path, pos[0]))
        log["planners"].append(p)
    return log


def experiment_identity(log):
    """What must agree between shards: the header without the machine, date, CPU block and total time."""
    keep, in_block, blocks = [], False, 0
    for i, text in enumerate(log["header"]):
        if text == "<<<|":
            in_block, blocks = True, blocks + 1
            continue
        if text == "|>>>":
            in_block = False
            continue
        if in_block and blocks == 2:  # the CPU block
            continue
        if i == log["total_index"] or text.startswith("Running on ") or text.startswith("Starting at "):
            continue
        keep.append(text)
    return keep


def merge(logs):
    first = logs[0]
    identity = experiment_identity(first)
    for log in logs[1:]:
        if experiment_identity(log) != identity:
            raise LogError("%s and %s: experiment %s differs (properties, setup, limits or enums)" % (
                first["path"], log["path"], first["name"]))
    header = list(first["header"])
    total = sum(log["total"] for log in logs)
    header[first["total_index"]] = "%r seconds spent to collect the data" % total
    planners, order = {}, []
    for log in logs:
        for p in log["planners"]:
            if p["name"] not in planners:
                planners[p["name"]] = {"common": p["common"], "properties": set(), "progress_names": p["progress_names"],
                                       "runs": []}
                order.append(p["name"])
            q = planners[p["name"]]
            if p["common"] != q["common"]:
                raise LogError("%s: planner %s has other settings than in %s" % (log["path"], p["name"], first["path"]))
            if p["progress_names"] != q["progress_names"] and p["runs"]:
                raise LogError("%s: planner %s has other progress properties" % (log["path"], p["name"]))
            q["properties"].update(p["properties"])
            progress = p["progress"] or [None] * len(p["runs"])
            q["runs"].extend(zip(p["runs"], progress))
    out = header + ["%d planners" % len(order)]
    for name in order:
        q = planners[name]
        names = sorted(q["properties"])
        runs = q["runs"]
        if "seed INTEGER" in names:
            runs = sorted(runs, key=lambda r: int(r[0].get("seed INTEGER") or 0))
        out += [name, "%d common properties" % len(q["common"])] + q["common"]
        out += ["%d properties for each run" % len(names)] + names + ["%d runs" % len(runs)]
        out += ["".join(run.get(n, "") + "; " for n in names) for run, _ in runs]
        if q["progress_names"]:
            if any(p is None for _, p in runs):
                raise LogError("planner %s: some shards have progress data and some do not" % name)
            out += ["%d progress properties for each run" % len(q["progress_names"])] + q["progress_names"]
            out += ["%d runs" % len(runs)] + [p for _, p in runs]
        out.append(".")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) < 3:
        sys.stderr.write("usage: %s OUT_DIR LOG [LOG ...]\n" % argv[0])
        return 2
    out_dir, paths = argv[1], argv[2:]
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        sys.stderr.write("%s: '%s' is not a folder\n" % (argv[0], out_dir))
        return 2
    try:
        logs = [parse(p) for p in paths]
        groups, order = {}, []
        for log in logs:
            if log["name"] not in groups:
                groups[log["name"]] = []
                order.append(log["name"])
            groups[log["name"]].append(log)
        texts = {name: merge(groups[name]) for name in order}
    except (OSError, LogError) as e:
        sys.stderr.write("%s: %s\n" % (argv[0], e))
        return 1
    os.makedirs(out_dir, exist_ok=True)
    for name in order:
        path = os.path.join(out_dir, name + ".log")
        tmp = path + ".tmp%d" % os.getpid()
        with open(tmp, "w") as f:
            f.write(texts[name])
        os.replace(tmp, path)
        print("%s: %d log(s) -> %s" % (argv[0], len(groups[name]), path))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
