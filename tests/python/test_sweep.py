"""scripts/sweep.py (shards on a local Dask cluster, retries, merge) and scripts/slurm_sweep.sh (one array task)."""

import csv
import os
import pathlib
import sqlite3
import stat
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SWEEP = ["--maps", "map1", "--seeds", "2", "--strategies", "nearest,maxent"]


@pytest.fixture(scope="module")
def bench():
    path = pathlib.Path(os.environ.get("SRM_BUILD_DIR") or ROOT / "build") / "bin" / "bench_exploration"
    if not path.exists():
        pytest.skip(f"{path} not built (set SRM_BUILD_DIR)")
    pytest.importorskip("distributed")
    return path


@pytest.fixture(scope="module")
def whole(bench, tmp_path_factory):
    """The sweep run by one process: {(strategy, seed): path length}."""
    out = tmp_path_factory.mktemp("whole") / "runs.csv"
    subprocess.run([str(bench)] + SWEEP + ["--quiet", "--csv", str(out)], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return {(r["strategy"], r["seed"]): r["path_length_m"] for r in csv.DictReader(f)}


def sweep(out, *args, bench):
    return subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "sweep.py"), str(out), *args,
                           "--bench", str(bench), "--"] + SWEEP, capture_output=True, text=True)


def flaky(tmp_path, bench, failures):
    """A stand-in for bench_exploration whose shard 2 fails its first ``failures`` tries."""
    wrapper = tmp_path / "flaky.sh"
    counter = tmp_path / "tries"
    wrapper.write_text(f"""#!/bin/bash
for a in "$@"; do if [[ $a == 2/2 ]]; then
  n=$(cat {counter} 2>/dev/null || echo 0); echo $((n + 1)) > {counter}
  if (( n < {failures} )); then echo "shard 2 broke" >&2; exit 7; fi
fi; done
exec {bench} "$@"
""")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IXUSR)
    return wrapper, counter


def test_shards_on_a_local_cluster_give_the_runs_of_one_process(bench, whole, tmp_path):
    out = tmp_path / "out"
    r = sweep(out, "--shards", "2", "--workers", "2", bench=bench)
    assert r.returncode == 0, r.stderr
    with open(out / "runs.csv") as f:
        rows = list(csv.DictReader(f))
    assert {(x["strategy"], x["seed"]): x["path_length_m"] for x in rows} == whole
    assert sorted(p.name for p in (out / "logs").iterdir()) == ["map1_exploration.log"]
    con = sqlite3.connect(out / "explore.db")
    got = {(p, str(s)): v for p, s, v in con.execute(
        "SELECT p.name, r.seed, r.path_length FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id")}
    con.close()
    assert got.keys() == whole.keys()
    for key, value in whole.items():
        assert got[key] == pytest.approx(float(value), rel=1e-9)


def test_a_failed_shard_is_run_again(bench, whole, tmp_path):
    wrapper, counter = flaky(tmp_path, bench, failures=1)
    out = tmp_path / "out"
    r = sweep(out, "--shards", "2", "--retries", "2", "--no-db", bench=wrapper)
    assert r.returncode == 0, r.stderr
    assert counter.read_text().strip() == "2"  # failed once, then done
    with open(out / "runs.csv") as f:
        assert len(list(csv.DictReader(f))) == len(whole)
    assert not (out / "explore.db").exists()


def test_a_shard_failing_every_try_fails_the_sweep_by_name(bench, tmp_path):
    wrapper, counter = flaky(tmp_path, bench, failures=99)
    out = tmp_path / "out"
    r = sweep(out, "--shards", "2", "--retries", "1", bench=wrapper)
    assert r.returncode == 1
    assert "shard 2/2 failed (exit 7)" in r.stderr and "shard 2 broke" in r.stderr
    assert counter.read_text().strip() == "2"  # the try and one retry
    assert not (out / "runs.csv").exists()


def test_bad_arguments_exit_2(bench, tmp_path):
    r = sweep(tmp_path / "o", "--shards", "0", bench=bench)
    assert r.returncode == 2
    r = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "sweep.py"), str(tmp_path / "o"), "--shards",
                        "2", "--bench", str(bench), "--", "--csv", "x.csv"], capture_output=True, text=True)
    assert r.returncode == 2 and "sets --shard, --ompl-log and --csv" in r.stderr


def test_slurm_array_task_runs_its_shard(bench, whole, tmp_path):
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="1", SLURM_ARRAY_TASK_COUNT="2", SRM_BENCH=str(bench))
    out = tmp_path / "out"
    r = subprocess.run(["bash", str(ROOT / "scripts" / "slurm_sweep.sh"), str(out)] + SWEEP, env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (out / "shards").iterdir()) == ["map1.shard2of2.log", "shard-2-of-2.csv"]
    with open(out / "shards" / "shard-2-of-2.csv") as f:
        rows = list(csv.DictReader(f))
    assert 0 < len(rows) < len(whole)
    for x in rows:
        assert whole[(x["strategy"], x["seed"])] == x["path_length_m"]
    env.pop("SLURM_ARRAY_TASK_ID")
    r = subprocess.run(["bash", str(ROOT / "scripts" / "slurm_sweep.sh"), str(out)], env=env,
                       capture_output=True, text=True)
    assert r.returncode != 0 and "SLURM_ARRAY_TASK_ID" in r.stderr
