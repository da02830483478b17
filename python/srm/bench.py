"""OMPL benchmark databases in Python: the planner runs of srm_ompl_benchmark and the explorations of
``bench_exploration --ompl-log`` (one experiment per map, one "planner" per strategy), as loaded by Debian's
``ompl_benchmark_statistics`` (``scripts/ompl_benchmark_db.sh DIR OUT.db``).

>>> db = srm.bench.read_database("out/explore.db")
>>> runs = db.runs()                      # numpy structured array, one row per run
>>> runs[runs["planner"] == "srm"]["path_length"]
>>> srm.bench.plot_progress(db, "coverage", experiment="map3_exploration")

Columns are the database's: ``path_length``, ``mission_time``, ``coverage``, ``stop_reason`` (an enum index;
:meth:`BenchmarkDatabase.enum` names it) ..., with ``experiment`` (the experiment's name), ``map`` (its map property,
when it has one) and ``planner`` (the planner's name) joined in. NULL becomes NaN in float columns and "" in text
ones. Standard library sqlite3 and numpy only.
"""
import sqlite3

import numpy as np


def _column_array(values):
    """A numpy array of one column: float when every value is a number or NULL (NULL -> NaN), else text."""
    if all(v is None or isinstance(v, (int, float)) for v in values):
        if values and all(isinstance(v, int) for v in values if v is not None) and None not in values:
            return np.asarray(values, dtype=np.int64)
        return np.asarray([np.nan if v is None else float(v) for v in values], dtype=float)
    return np.asarray(["" if v is None else str(v) for v in values])


def _records(names, rows):
    columns = [_column_array([r[i] for r in rows]) for i in range(len(names))]
    dtype = [(n, c.dtype) for n, c in zip(names, columns)]
    out = np.empty(len(rows), dtype=dtype)
    for n, c in zip(names, columns):
        out[n] = c
    return out


class BenchmarkDatabase:
    """An OMPL benchmark database (SQLite), read-only."""

    def __init__(self, path):
        self.path = str(path)
        try:
            self._con = sqlite3.connect("file:%s?mode=ro" % self.path, uri=True)
            tables = {r[0] for r in self._con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.Error as e:
            raise OSError(f"{self.path}: not an SQLite database ({e})") from e
        missing = {"experiments", "plannerConfigs", "runs"} - tables
        if missing:
            self._con.close()
            raise OSError(f"{self.path}: not an OMPL benchmark database (no table {', '.join(sorted(missing))})")
        self._has_progress = "progress" in tables

    def close(self):
        self._con.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _columns(self, table):
        return [r[1] for r in self._con.execute(f"PRAGMA table_info({table})")]

    def experiments(self):
        """One row per experiment: name, totaltime, ..., and its experiment properties (map, rooms, ...)."""
        names = self._columns("experiments")
        return _records(names, self._con.execute("SELECT * FROM experiments ORDER BY id").fetchall())

    def planners(self):
        """One row per planner configuration: id, name, settings ("key = value" lines joined by ';')."""
        return _records(["id", "name", "settings"],
                        self._con.execute("SELECT id, name, settings FROM plannerConfigs ORDER BY id").fetchall())

    def settings(self, planner_id):
        """A planner configuration's settings as a dict."""
        row = self._con.execute("SELECT settings FROM plannerConfigs WHERE id = ?", (int(planner_id),)).fetchone()
        if row is None:
            raise KeyError(f"no planner configuration {planner_id} in {self.path}")
        out = {}
        for item in (row[0] or "").split(";"):
            if " = " in item:
                key, value = item.strip().split(" = ", 1)
                out[key] = value
        return out

    def enum(self, name):
        """The names of an enum's values, by value: ``db.enum("stop_reason")[run["stop_reason"]]``."""
        rows = self._con.execute("SELECT value, description FROM enums WHERE name = ? ORDER BY value",
                                 (name,)).fetchall()
        if not rows:
            raise KeyError(f"no enum '{name}' in {self.path}")
        return [d for _, d in rows]

    def runs(self, experiment=None, planner=None):
        """The runs (all, or of one experiment and / or planner name), with ``experiment``, ``map`` and
        ``planner`` joined in."""
        cols = [c for c in self._columns("runs")]
        exp_cols = self._columns("experiments")
        select = ", ".join("r.%s" % c for c in cols)
        map_col = "e.map" if "map" in exp_cols else "e.name"
        sql = (f"SELECT {select}, e.name, {map_col}, p.name FROM runs r JOIN experiments e ON r.experimentid = e.id "
               f"JOIN plannerConfigs p ON r.plannerid = p.id")
        where, args = [], []
        if experiment is not None:
            where.append("e.name = ?")
            args.append(experiment)
        if planner is not None:
            where.append("p.name = ?")
            args.append(planner)
        if where:
            sql += " WHERE " + " AND ".join(where)
        rows = self._con.execute(sql + " ORDER BY r.id", args).fetchall()
        return _records(cols + ["experiment", "map", "planner"], rows)

    def progress(self, run_id):
        """One run's progress samples (time, coverage, entropy, ...), by time."""
        if not self._has_progress:
            return _records(["runid", "time"], [])
        names = self._columns("progress")
        rows = self._con.execute("SELECT * FROM progress WHERE runid = ? ORDER BY time", (int(run_id),)).fetchall()
        return _records(names, rows)


def read_database(path):
    """Open an OMPL benchmark database: a :class:`BenchmarkDatabase` (use it in a ``with`` block or close it)."""
    return BenchmarkDatabase(path)


def exploration_summary(db):
    """Per (experiment, strategy): runs, fraction explored, median path length, mission time and coverage, as a
    list of dicts in the order the runs appear."""
    runs = db.runs()
    if "coverage" not in runs.dtype.names:
        return []
    reasons = db.enum("stop_reason")
    out, index = [], {}
    for r in runs:
        if np.isnan(r["coverage"]):
            continue
        key = (r["experiment"], r["planner"])
        if key not in index:
            index[key] = len(out)
            out.append({"experiment": r["experiment"], "map": r["map"], "strategy": r["planner"], "rows": []})
        out[index[key]]["rows"].append(r)
    for group in out:
        rows = group.pop("rows")
        group["runs"] = len(rows)
        group["explored"] = sum(reasons[int(r["stop_reason"])] == "explored" for r in rows) / len(rows)
        for field in ("path_length", "mission_time", "coverage"):
            group[field] = float(np.median([r[field] for r in rows]))
    return out


def progress_band(db, quantity="coverage", experiment=None, planner=None, samples=200):
    """Mean, min and max of ``quantity`` over the runs of one planner (strategy), on a common time grid from 0 to
    the longest run (a run that has ended keeps its last value). Returns (times, mean, low, high)."""
    runs = db.runs(experiment=experiment, planner=planner)
    if len(runs) == 0:
        raise ValueError(f"no runs of planner {planner!r} in experiment {experiment!r}")
    series = [db.progress(r["id"]) for r in runs]
    series = [s for s in series if len(s) > 0]
    if not series:
        raise ValueError(f"the runs of planner {planner!r} have no progress data")
    if quantity not in series[0].dtype.names:
        raise ValueError(f"quantity: '{quantity}' is not a progress property ({', '.join(series[0].dtype.names)})")
    end = max(float(s["time"][-1]) for s in series)
    times = np.linspace(0.0, end, samples)
    values = np.vstack([np.interp(times, s["time"], s[quantity]) for s in series])
    return times, values.mean(axis=0), values.min(axis=0), values.max(axis=0)


def plot_progress(db, quantity="coverage", experiment=None, ax=None, planners=None):
    """Fig. 8 from a database: ``quantity`` (a progress property: coverage, entropy, path_length, ...) over mission
    time, the mean over the runs of each strategy with a band from their minimum to their maximum. Returns the
    axes."""
    from srm import plotting  # noqa: F401  (the Agg backend before pyplot)
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    names = planners
    if names is None:
        names = []
        for r in db.runs(experiment=experiment):
            if r["planner"] not in names:
                names.append(r["planner"])
    for name in names:
        t, mean, low, high = progress_band(db, quantity, experiment, name)
        (line,) = ax.plot(t, mean, label=name, linewidth=1.3)
        ax.fill_between(t, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("mission time [s]")
    ax.set_ylabel(quantity.replace("_", " "))
    if experiment:
        ax.set_title(experiment, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax
