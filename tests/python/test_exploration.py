"""Exploration bindings: the exploration loop, options, reference tour, strategies' helpers, labels, plotting."""
import math

import numpy as np
import pytest

import srm
from srm import plotting

# Wall-clock caps far above what a query needs: the runs are then bounded by their fixed iteration counts only, so
# that equal seeds give equal trajectories even on a loaded machine.
DETERMINISTIC = dict(planning_time=60.0, optimization_time=60.0)


@pytest.fixture(scope="module")
def map4_world():
    return srm.world_of("map4", resolution=0.05)


@pytest.fixture(scope="module")
def map4_run(map4_world):
    """The paper's strategy on map4 at 0.05 m/cell, run to the end with run()."""
    decisions = []
    result = srm.explore(map4_world, strategy="srm", seed=1, on_decision=lambda e: decisions.append(e.pose),
                         **DETERMINISTIC)
    result.callback_poses = decisions
    return result


@pytest.fixture(scope="module")
def small_world():
    return srm.world_of("map4", resolution=0.1)


def test_full_exploration_of_map4(map4_run, map4_world):
    m = map4_run.metrics
    assert m.map == "map4" and m.strategy == "srm" and m.planner == "srm" and m.seed == 1
    assert m.finished and m.stop_reason == "explored"
    assert m.coverage >= 0.95
    assert m.collisions == 0
    assert srm.count_trajectory_collisions(map4_world, map4_run, radius=0.2) == 0
    assert m.path_length > 10.0 and m.mission_time >= m.travel_time > 0.0
    assert m.decisions == len(map4_run.decisions) == len(map4_run.callback_poses) > 3
    assert m.as_dict()["coverage"] == m.coverage

    series = map4_run.time_series
    assert series.dtype.names == ("mission_time", "travel_time", "path_length", "entropy", "explored_area",
                                  "coverage")
    assert len(series) == m.scans
    assert np.all(np.diff(series["mission_time"]) >= 0) and np.all(np.diff(series["path_length"]) >= 0)
    assert series["coverage"][-1] == pytest.approx(m.coverage)
    assert series["entropy"][-1] == pytest.approx(m.final_entropy)
    assert series["entropy"][-1] < series["entropy"][0]

    trajectory = map4_run.trajectory
    assert trajectory.ndim == 2 and trajectory.shape[1] == 4 and len(trajectory) >= m.scans
    assert np.all(np.diff(trajectory[:, 0]) >= 0)
    assert trajectory[-1, 0] == pytest.approx(m.travel_time)
    steps = np.hypot(*np.diff(trajectory[:, 1:3], axis=0).T)
    assert steps.sum() == pytest.approx(m.path_length, rel=1e-6)

    exploration = map4_run.exploration
    assert exploration.done and not exploration.step()
    assert exploration.pose.x == trajectory[-1, 1] and exploration.pose.y == trajectory[-1, 2]
    assert len(exploration.road_map) == m.road_map_vertices
    covered = exploration.reachable_cells() & (exploration.grid.states != int(srm.CellState.Unknown))
    assert np.count_nonzero(covered) / np.count_nonzero(exploration.reachable_cells()) == pytest.approx(m.coverage)


def test_same_seed_same_trajectory_step_by_step(map4_run, map4_world):
    # A second run with the same seed, by step(): the same trajectory and decisions as run().
    exploration = srm.Exploration(map4_world, strategy="srm", seed=1, **DETERMINISTIC)
    assert not exploration.done and exploration.result.metrics.stop_reason == ""
    start = exploration.pose
    assert exploration.trajectory().shape == (1, 4)
    assert (start.x, start.y) == pytest.approx((map4_world.start.x, map4_world.start.y))
    steps = 0
    while exploration.step():
        steps += 1
        assert len(exploration.result.decisions) >= steps
        assert exploration.trajectory()[-1, 1] == exploration.pose.x
        if steps == 1:
            assert len(exploration.current_path) >= 2
    assert exploration.done
    result = exploration.result
    np.testing.assert_array_equal(result.trajectory, map4_run.trajectory)
    assert [d.goal.tolist() for d in result.decisions] == [d.goal.tolist() for d in map4_run.decisions]
    assert result.metrics.path_length == map4_run.metrics.path_length
    assert result.metrics.coverage == map4_run.metrics.coverage
    np.testing.assert_array_equal(result.time_series["travel_time"], map4_run.time_series["travel_time"])


def test_other_seed_other_trajectory(map4_run, map4_world):
    exploration = srm.Exploration(map4_world, strategy="srm", seed=2, **DETERMINISTIC)
    for _ in range(3):
        assert exploration.step()
    trajectory = exploration.trajectory()
    reference = map4_run.trajectory[: len(trajectory)]
    assert trajectory.shape != reference.shape or not np.array_equal(trajectory, reference)


def test_options_defaults_and_fields():
    options = srm.ExplorationOptions()
    assert options.strategy == "srm" and options.planner == "" and options.optimize is None
    assert options.seed == 1 and options.robot.radius == 0.2 and options.start is None
    assert options.frontier_method == srm.FrontierMethod.Srm
    assert options.road_map.bridge_radius == 2.0 and options.road_map.neighbour_radius == 6.0
    assert options.road_map.max_neighbours == 12
    options.robot.radius = 0.25  # nested settings change in place
    options.start = (1.0, 2.0)
    options.frontier_method = "wfd"
    assert options.robot.radius == 0.25 and options.start.x == 1.0 and options.start.yaw == 0.0
    assert options.frontier_method == srm.FrontierMethod.Wavefront
    copy = options.copy()
    copy.seed = 7
    assert options.seed == 1
    options = srm.ExplorationOptions(strategy="nearest", seed=3, optimize=False, lambda_=0.5,
                                     robot=srm.RobotModel(radius=0.15), start=srm.Pose2D(1.0, 1.0, 0.5))
    assert (options.strategy, options.seed, options.optimize, options.lambda_) == ("nearest", 3, False, 0.5)
    assert options.robot.radius == 0.15 and options.start.yaw == 0.5
    assert srm.strategy_names() == ["srm", "nearest", "maxent", "combined"]


@pytest.mark.parametrize("fields, name", [
    (dict(max_decisions=0), "max_decisions"),
    (dict(cem_samples=1), "cem_samples"),
    (dict(planning_time=0.0), "planning_time"),
    (dict(misclassification_rate=1.5), "misclassification_rate"),
    (dict(lambda_=-1.0), "lambda_"),
    (dict(robot=srm.RobotModel(max_speed=-1.0)), "robot.max_speed"),
    (dict(planner="dijkstra"), "planner"),
    (dict(labeller="oracle"), "labeller"),
])
def test_options_validation_names_the_field(fields, name, small_world):
    options = srm.ExplorationOptions(**fields)
    with pytest.raises(srm.InvalidArgument, match=name.replace(".", r"\.")):
        options.validate()
    with pytest.raises(ValueError, match=name.replace(".", r"\.")):
        srm.Exploration(small_world, options)


def test_exploration_argument_errors(small_world):
    with pytest.raises(ValueError, match="teleport"):
        srm.Exploration(small_world, strategy="teleport")
    with pytest.raises(ValueError, match="start"):
        srm.Exploration(small_world, start=(-100.0, 0.0))
    with pytest.raises(ValueError, match="frontier_method"):
        srm.ExplorationOptions(frontier_method="magic")
    with pytest.raises(TypeError):
        srm.Exploration(small_world, srm.ExplorationOptions(), no_such_field=1)
    with pytest.raises(ValueError, match="map"):
        srm.explore("no_such_map")
    with pytest.raises(TypeError):
        srm.ExplorationOptions(max_decisions=-1)
    # A world without labels has no ground truth to label with.
    m = srm.MapFile()
    m.geometry = srm.GridGeometry(resolution=0.1, width=40, height=40)
    data = np.full((40, 40), 100, dtype=np.int8)
    data[1:-1, 1:-1] = 0
    m.data = data
    room = srm.World(m, name="room")
    with pytest.raises(ValueError, match="ground-truth"):
        srm.Exploration(room, labeller="ground-truth")
    assert srm.default_start(room).x == pytest.approx(2.0, abs=0.1)


def test_nearest_on_a_room_and_files(tmp_path):
    m = srm.MapFile()
    m.geometry = srm.GridGeometry(resolution=0.1, width=60, height=40)
    data = np.full((40, 60), 100, dtype=np.int8)
    data[1:-1, 1:-1] = 0
    m.data = data
    result = srm.explore(srm.World(m, name="room"), strategy="nearest", seed=1, resolution=0.1)
    assert result.metrics.finished and result.metrics.coverage >= 0.95 and result.metrics.labeller == "geometric"
    result.write_metrics_json(str(tmp_path / "metrics.json"), reference_length=4.0)
    srm.write_time_series_csv(str(tmp_path / "ts.csv"), result)
    result.write_trajectory_csv(str(tmp_path / "trajectory.csv"))
    result.write_decisions_csv(str(tmp_path / "decisions.csv"))
    import json
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["coverage"] == pytest.approx(result.metrics.coverage) and metrics["reference_path_length_m"] == 4.0
    rows = (tmp_path / "ts.csv").read_text().strip().splitlines()
    assert len(rows) == len(result.time_series) + 1
    with pytest.raises(srm.FileError):
        result.write_metrics_json(str(tmp_path / "missing" / "dir" / "m.json"))


def test_reference_tour(small_world):
    start = small_world.start
    reference = srm.reference_tour(small_world)
    assert reference.tour_length > 10.0
    viewpoints = reference.viewpoints
    assert viewpoints.ndim == 2 and viewpoints.shape[1] == 2 and len(viewpoints) >= 3
    assert np.hypot(viewpoints[0, 0] - start.x, viewpoints[0, 1] - start.y) < 0.1
    assert reference.coverage >= 0.99
    path = reference.path
    assert path.shape[1] == 2 and len(path) >= len(viewpoints)  # viewpoints are corners of the path
    assert np.hypot(*np.diff(path, axis=0).T).sum() == pytest.approx(reference.tour_length, rel=1e-6)
    reachable = srm.reachable_free_cells(small_world, start)
    seen = reference.seen
    assert seen.shape == reachable.shape == (small_world.geometry.height, small_world.geometry.width)
    assert np.count_nonzero(seen) == reference.seen_cells and not np.any(seen & ~reachable)
    assert np.count_nonzero(reachable) == reference.reachable_cells
    assert reference.seen_cells >= 0.99 * reference.visible_cells and reference.visible_cells <= reference.reachable_cells
    assert reference.tour_length <= reference.constructed_length + 1e-9
    unimproved = srm.reference_tour(small_world, improvement_rounds=0)
    assert unimproved.tour_length == pytest.approx(reference.constructed_length)
    assert srm.reachable_free_area(small_world, start) == pytest.approx(reference.reachable_area)
    placements = srm.reachable_placement_cells(small_world, (start.x, start.y))
    distances = srm.grid_path_distances(small_world.geometry, placements,
                                        small_world.geometry.world_to_cell((start.x, start.y)))
    assert np.all(np.isfinite(distances[placements])) and np.all(np.isinf(distances[~placements]))
    with pytest.raises(ValueError, match="coverageTarget"):
        srm.reference_tour(small_world, coverage_target=0.0)
    with pytest.raises(ValueError, match="outside"):
        srm.reference_tour(small_world, start=(-50.0, -50.0))


def test_tsp_order():
    points = np.array([[0.0, 0.0], [3.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    distances = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1))
    order = srm.tsp_order(distances)
    assert order == [0, 2, 3, 1]
    assert srm.tour_length(order, distances) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="square"):
        srm.tsp_order(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="symmetric"):
        srm.tsp_order(np.array([[0.0, 1.0], [2.0, 0.0]]))


def test_geometric_labels_and_labellers():
    rendered = srm.render_map("map4", resolution=0.1)
    labels = srm.geometric_labels(rendered.map)
    g = rendered.map.geometry
    assert labels.cells.shape == (g.height, g.width)
    types = {r.type for r in labels.regions}
    assert len(labels.regions) >= 4 and types == {srm.PlaceType.Room, srm.PlaceType.Connection}
    assert set(np.unique(labels.cells)) - {0} == {r.id for r in labels.regions}
    assert np.all(labels.cells[rendered.map.data != 0] == 0)
    grid = srm.OccupancyGrid.from_map(rendered.map)
    assert len(srm.classify_regions(grid, rendered.labels)) == len(rendered.labels.regions)
    truth = srm.GroundTruthLabeller(rendered.labels)
    truth.update(grid)
    label = truth.label_at((rendered.start.x, rendered.start.y))
    assert label is not None and label.region_id >= 1
    with pytest.raises(ValueError, match="door_?[wW]idth"):
        srm.geometric_labels(grid, door_width=-1.0)


def test_frontier_detectors():
    tour = srm.explore_tour("map1", 0.3, resolution=0.1)
    grid, road_map = tour.recorder.grid, tour.recorder.road_map
    naive = srm.FrontierDetector("naive").detect(grid)
    wfd = srm.FrontierDetector(srm.FrontierMethod.Wavefront).detect(grid, robot=(tour.pose.x, tour.pose.y))
    assert len(naive) >= len(wfd) > 0
    assert set(wfd.linear_cells(grid.geometry)) <= set(naive.linear_cells(grid.geometry))
    labels = naive.labels(grid.geometry)
    assert labels.shape == grid.states.shape and labels.max() == len(naive)
    for cluster in naive.clusters:
        assert cluster.cells.shape == (len(cluster), 2) and len(cluster) >= 10
    detector = srm.FrontierDetector("srm", min_cluster_size=5)
    assert detector.name == "srm" and detector.options.min_cluster_size == 5
    found = detector.detect(grid, road_map)
    assert len(found.vertex_gain) == len(road_map) and len(found) > 0
    with pytest.raises(ValueError, match="magic"):
        srm.FrontierDetector("magic")


def test_plotting_writes_pngs(map4_run, small_world, tmp_path):
    quick = srm.explore(small_world, strategy="nearest", seed=1)
    out = tmp_path / "run.png"
    plotting.save_run(map4_run, out, dpi=60)
    data = out.read_bytes()
    assert len(data) > 5000 and data[:8] == b"\x89PNG\r\n\x1a\n"

    ax = plotting.plot_exploration(quick.exploration)
    plotting.plot_reference_tour(srm.reference_tour(small_world, compute_path=True), ax)
    ax.figure.savefig(tmp_path / "reference_tour.png", dpi=50)
    plotting.plt.close(ax.figure)

    fig = plotting.plot_coverage_entropy({"srm (0.05 m)": map4_run, "nearest (0.1 m)": quick})
    out = tmp_path / "curves.png"
    fig.savefig(out, dpi=60)
    plotting.plt.close(fig)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax = plotting.plot_curves([map4_run, quick], "path_length", time="travel_time")
    assert len(ax.lines) == 2
    plotting.plt.close(ax.figure)
    with pytest.raises(ValueError):
        plotting.plot_curves([quick], "speed")

    image = quick.exploration.render(scale=1)
    assert image.dtype == np.uint8 and image.shape == (small_world.geometry.height, small_world.geometry.width, 3)
    quick.exploration.save_render(str(tmp_path / "cpp.png"))
    assert (tmp_path / "cpp.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert math.isfinite(quick.metrics.path_length)


def test_decision_breakdown_adds_up(map4_run, tmp_path, capsys):
    """scripts/decision_breakdown.py on a run's files: per-decision metres sum to the path, bad folders exit 2."""
    import importlib.util
    import pathlib
    script = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "decision_breakdown.py"
    spec = importlib.util.spec_from_file_location("decision_breakdown", script)
    breakdown = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(breakdown)

    run = tmp_path / "run"
    run.mkdir()
    map4_run.write_metrics_json(str(run / "metrics.json"))
    srm.write_time_series_csv(str(run / "timeseries.csv"), map4_run)
    map4_run.write_decisions_csv(str(run / "decisions.csv"))
    assert sum(d.driven for d in map4_run.decisions) == pytest.approx(map4_run.metrics.path_length, rel=1e-9)
    assert all(d.outcome in breakdown.OUTCOMES for d in map4_run.decisions)

    loaded = breakdown.load_run(str(run), 200.0)
    rows = breakdown.table([loaded])
    assert sum(r["n"] for r in rows.values()) == len(map4_run.decisions)
    assert sum(r["m"] for r in rows.values()) == pytest.approx(map4_run.metrics.path_length, rel=1e-6)
    assert set(rows) <= {"room", "connection"}  # the srm strategy's two cases
    assert 0.0 <= loaded["transit"] <= map4_run.metrics.path_length + 1e-9
    assert breakdown.main([str(run)]) == 0
    assert "path %.1f m" % map4_run.metrics.path_length in capsys.readouterr().out

    assert breakdown.main([str(tmp_path / "nothing")]) == 2
    assert "no metrics.json" in capsys.readouterr().err


def test_reference_tour_starts_where_the_exploration_starts(tmp_path):
    """On a map without a start, the reference tour's default start is the exploration's (srm explore's) start."""
    m = srm.MapFile()
    m.geometry = srm.GridGeometry(resolution=0.1, width=40, height=30)
    data = np.full((30, 40), 100, dtype=np.int8)
    data[2:-2, 2:-2] = 0
    data[2:-2, 19:21] = 100  # a wall with a gap: two rooms
    data[12:16, 19:21] = 0
    m.data = data
    world = srm.World(m, name="two rooms")
    start = srm.exploration_start(world)
    tour = srm.reference_tour(world)
    assert np.hypot(tour.viewpoints[0][0] - start.x, tour.viewpoints[0][1] - start.y) < 1e-9
    assert srm.exploration_start(world, start=(1.0, 1.0)).x == 1.0


def test_plan_path_on_a_known_and_a_partial_map():
    """srm.plan_path(): SRM and an OMPL planner on map1, CEM on a partial map, bad queries refused by name."""
    rendered = srm.render_map("map1", 0.1)
    world = srm.World.from_rendered(rendered)
    start = (rendered.start.x, rendered.start.y)
    goal = (14.0, 7.0)
    assert world.disc_fits(goal, 0.45)
    for planner in ("srm", "rrtconnect"):
        r = srm.plan_path(rendered, start, goal, planner=planner, planning_time=10.0, seed=3)
        assert r.solved, planner
        assert r.path.shape[1] == 2 and len(r.path) >= 2
        assert np.allclose(r.path[0], start) and np.allclose(r.path[-1], goal)
        seg = np.linalg.norm(np.diff(r.path, axis=0), axis=1)
        assert r.length == pytest.approx(seg.sum())
        for a, b in zip(r.path[:-1], r.path[1:]):  # the disc fits the ground truth every 2 cm
            for t in np.linspace(0.0, 1.0, max(2, int(np.linalg.norm(b - a) / 0.02) + 1)):
                assert world.disc_fits(tuple(a + t * (b - a)), 0.2), planner
        again = srm.plan_path(rendered, start, goal, planner=planner, planning_time=10.0, seed=3)
        assert np.array_equal(again.path, r.path), planner
    # By name, and on a partial map with CEM.
    assert srm.plan_path("map1", start, goal, resolution=0.1, planning_time=10.0).solved
    partial = srm.MapFile()
    partial.geometry, partial.meta = rendered.map.geometry, rendered.map.meta
    data = rendered.map.data.copy()
    data[:, data.shape[1] // 2:] = -1  # the east half not known yet
    partial.data = data
    r = srm.plan_path(partial, start, goal, planning_time=10.0, optimize=True, lambda_=0.05)
    assert r.solved and r.information_before > 0.0 and r.information_after >= r.information_before - 1e-9
    with pytest.raises(srm.InvalidArgument, match="unknown planner 'dijkstra'"):
        srm.plan_path(rendered, start, goal, planner="dijkstra")
    with pytest.raises(srm.InvalidArgument, match="does not fit at the goal"):
        srm.plan_path(rendered, start, (0.05, 0.05))
    with pytest.raises(srm.InvalidArgument, match="robot_radius"):
        srm.plan_path(rendered, start, goal, robot_radius=-1.0)
