"""scripts/merge_benchmark_logs.py on hand-written OMPL benchmark logs (the format of BenchmarkLog.h), and srm.bench on
the database of a tiny bench_exploration sweep."""

import csv
import os
import pathlib
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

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


@pytest.fixture(scope="module")
def exploration_db(tmp_path_factory):
    """A database of a tiny sweep (map4, nearest and maxent, seed 1) through bench_exploration --ompl-log and
    scripts/ompl_benchmark_db.sh, with the sweep's CSV."""
    build = os.environ.get("SRM_BUILD_DIR")
    bench = pathlib.Path(build or "build") / "bin" / "bench_exploration"
    if not bench.exists():
        pytest.skip(f"{bench} not built (set SRM_BUILD_DIR)")
    work = tmp_path_factory.mktemp("exploration_db")
    logs, csv_path, db = work / "logs", work / "runs.csv", work / "out.db"
    subprocess.run([str(bench), "--maps", "map4", "--seeds", "1", "--strategies", "nearest,maxent", "--quiet",
                    "--ompl-log", str(logs), "--csv", str(csv_path)], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["bash", str(SCRIPT.parent / "ompl_benchmark_db.sh"), str(logs), str(db), "--no-plots"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    return db, rows


def test_bench_reads_the_runs_of_the_sweep(exploration_db):
    from srm import bench

    path, expected = exploration_db
    with bench.read_database(path) as db:
        exps = db.experiments()
        assert list(exps["name"]) == ["map4_exploration"] and exps["map"][0] == "map4" and exps["rooms"][0] >= 1
        runs = db.runs()
        assert sorted(runs["planner"]) == ["maxent", "nearest"]
        for want in expected:
            got = runs[runs["planner"] == want["strategy"]]
            assert len(got) == 1
            assert got["path_length"][0] == pytest.approx(float(want["path_length_m"]), rel=1e-9)
            assert got["coverage"][0] == pytest.approx(float(want["coverage"]), rel=1e-9)
            assert db.enum("stop_reason")[int(got["stop_reason"][0])] == want["stop_reason"]
            settings = db.settings(got["plannerid"][0])
            assert settings["strategy"] == want["strategy"] and settings["planner"] == want["planner"]
            progress = db.progress(got["id"][0])
            assert len(progress) > 10 and np.all(np.diff(progress["time"]) > 0)
            assert progress["coverage"][-1] == pytest.approx(got["coverage"][0])
        assert len(db.runs(experiment="map4_exploration", planner="nearest")) == 1
        assert len(db.runs(planner="nobody")) == 0
        summary = bench.exploration_summary(db)
        assert [s["strategy"] for s in summary] == ["nearest", "maxent"]
        assert all(s["runs"] == 1 and s["explored"] == 1.0 for s in summary)
        with pytest.raises(KeyError):
            db.enum("no_such_enum")


def test_bench_progress_band_and_plot(exploration_db, tmp_path):
    from srm import bench

    path, _ = exploration_db
    with bench.read_database(path) as db:
        t, mean, low, high = bench.progress_band(db, "coverage", planner="nearest", samples=50)
        assert len(t) == 50 and t[0] == 0.0
        assert np.all(low <= mean + 1e-12) and np.all(mean <= high + 1e-12)
        assert mean[-1] > 0.99 and np.all(np.diff(mean) >= -1e-3)  # coverage grows (a cell may fall back to Unknown)
        with pytest.raises(ValueError, match="quantity"):
            bench.progress_band(db, "speed", planner="nearest")
        with pytest.raises(ValueError, match="no runs"):
            bench.progress_band(db, "coverage", planner="nobody")
        ax = bench.plot_progress(db, "entropy", experiment="map4_exploration")
        png = tmp_path / "fig8.png"
        ax.figure.savefig(png)
        assert png.stat().st_size > 1000


def test_bench_refuses_what_is_no_benchmark_database(tmp_path):
    from srm import bench

    text = tmp_path / "not.db"
    text.write_text("hello")
    with pytest.raises(OSError, match="not.db"):
        bench.read_database(text)
    empty = tmp_path / "empty.db"
    sqlite3.connect(empty).execute("CREATE TABLE x (a)").connection.close()
    with pytest.raises(OSError, match="no table"):
        bench.read_database(empty)
