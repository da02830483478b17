"""scripts/merge_benchmark_logs.py on hand-written OMPL benchmark logs (the format of BenchmarkLog.h)."""

import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "merge_benchmark_logs.py"


def shard_log(runs, total="2.5", rooms="4", host="a", extra_property=None):
    """A log of experiment map1_exploration with planner srm and the given (seed, path) runs."""
    props = ["path length REAL", "seed INTEGER"] + ([extra_property] if extra_property else [])
    lines = ["OMPL version 1.5.2", "Experiment map1_exploration", "1 experiment properties", "rooms INTEGER = " + rooms,
             "Running on " + host, "Starting at 2026-01-01T00:00:00", "<<<|", "setup", "|>>>", "<<<|", "cpu " + host,
             "|>>>", "1 is the random seed", "60 seconds per run", "0 MB per run", "2 runs per planner",
             total + " seconds spent to collect the data", "1 enum type", "stop_reason|explored|stuck", "1 planners",
             "srm", "1 common properties", "lambda = 1", "%d properties for each run" % len(props)] + props
    lines.append("%d runs" % len(runs))
    for seed, path in runs:
        lines.append("%s; %d; " % (path, seed) + ("7; " if extra_property else ""))
    lines += ["2 progress properties for each run", "time REAL", "coverage REAL", "%d runs" % len(runs)]
    lines += ["0,0,;1,0.%d,;" % seed for seed, _ in runs]
    lines.append(".")
    return "\n".join(lines) + "\n"


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT)] + [str(a) for a in args], capture_output=True, text=True)


def test_merges_shards_into_one_experiment_sorted_by_seed(tmp_path):
    a, b = tmp_path / "map1.shard1of2.log", tmp_path / "map1.shard2of2.log"
    a.write_text(shard_log([(1, "10.5"), (3, "12")], total="2.5", host="a"))
    b.write_text(shard_log([(2, "11")], total="1.5", host="b", extra_property="decisions INTEGER"))
    out = tmp_path / "merged"
    r = run(out, a, b)
    assert r.returncode == 0, r.stderr
    text = (out / "map1_exploration.log").read_text().split("\n")
    assert "4.0 seconds spent to collect the data" in text
    assert "Running on a" in text  # the first shard's header
    i = text.index("3 properties for each run")
    assert text[i + 1:i + 4] == ["decisions INTEGER", "path length REAL", "seed INTEGER"]
    assert text[i + 4] == "3 runs"
    # Sorted by seed; a property a shard did not have stays empty.
    assert text[i + 5:i + 8] == ["; 10.5; 1; ", "7; 11; 2; ", "; 12; 3; "]
    j = text.index("2 progress properties for each run")
    assert text[j + 3] == "3 runs"
    assert text[j + 4:j + 7] == ["0,0,;1,0.1,;", "0,0,;1,0.2,;", "0,0,;1,0.3,;"]
    assert text[-2:] == [".", ""]
    assert not list(out.glob("*.tmp*"))


def test_refuses_shards_of_different_experiments(tmp_path):
    a, b = tmp_path / "a.log", tmp_path / "b.log"
    a.write_text(shard_log([(1, "10")]))
    b.write_text(shard_log([(2, "11")], rooms="5"))
    out = tmp_path / "merged"
    r = run(out, a, b)
    assert r.returncode == 1
    assert "a.log" in r.stderr and "b.log" in r.stderr and "differs" in r.stderr
    assert not out.exists()


def test_names_the_file_and_line_of_a_broken_log(tmp_path):
    good, bad = tmp_path / "good.log", tmp_path / "bad.log"
    good.write_text(shard_log([(1, "10")]))
    broken = shard_log([(2, "11")]).replace("11; 2; ", "11; ")
    bad.write_text(broken)
    r = run(tmp_path / "merged", good, bad)
    assert r.returncode == 1
    assert "bad.log:" in r.stderr and "1 values for 2 properties" in r.stderr
    truncated = tmp_path / "truncated.log"
    truncated.write_text("\n".join(shard_log([(1, "10")]).split("\n")[:25]))
    r = run(tmp_path / "merged", truncated)
    assert r.returncode == 1 and "truncated.log" in r.stderr


def test_bad_arguments_exit_2(tmp_path):
    assert run().returncode == 2
    f = tmp_path / "file"
    f.write_text("x")
    log = tmp_path / "a.log"
    log.write_text(shard_log([(1, "10")]))
    assert run(f, log).returncode == 2
