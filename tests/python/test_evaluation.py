"""Evaluation bindings: embedded maps, world, laser, tour recorder, plotting."""
import gc

import numpy as np
import pytest

import srm
from srm import plotting


def test_embedded_map_names_and_footprints():
    assert srm.embedded_map_names() == ["map1", "map2", "map3", "map4"]
    areas = {name: srm.render_map(name, resolution=0.1).footprint_area for name in srm.embedded_map_names()}
    assert areas == pytest.approx({"map1": 225.0, "map2": 300.0, "map3": 320.0, "map4": 260.0})
    with pytest.raises(ValueError, match="map1"):
        srm.render_map("nope")


def test_rendered_map_arrays():
    rendered = srm.render_map("map1")
    data, labels = rendered.map.data, rendered.labels.cells
    g = rendered.map.geometry
    assert data.shape == labels.shape == (g.height, g.width)
    assert set(np.unique(data)) <= {-1, 0, 100}
    assert np.all(labels[data != 0] == 0) and np.any(labels > 0)


def closed_room():
    """2 m x 2 m at 0.1 m: free inside, walls on the border."""
    m = srm.MapFile()
    m.geometry = srm.GridGeometry(resolution=0.1, origin=(0.0, 0.0), width=20, height=20)
    data = np.full((20, 20), 100, dtype=np.int8)
    data[1:-1, 1:-1] = 0
    m.data = data
    return srm.World(m, name="room")


def test_laser_in_closed_room_is_finite_and_seeded():
    world = closed_room()
    config = srm.LaserConfig(beams=180)
    pose = srm.Pose2D(1.0, 1.0, 0.3)
    a = srm.Laser(config, seed=7).scan(world, pose).ranges
    b = srm.Laser(config, seed=7).scan(world, (1.0, 1.0, 0.3)).ranges
    c = srm.Laser(config, seed=8).scan(world, pose).ranges
    assert a.shape == (180,) and np.all(np.isfinite(a))
    assert np.all((a > 0.7) & (a < 1.5))  # walls 0.9 m away, corners 1.27 m
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_tour_recorder_half_of_map1(tmp_path):
    result = srm.explore_tour("map1", 0.5)
    recorder, g = result.recorder, result.geometry
    assert 0.5 <= recorder.fraction < 0.51
    assert result.states.shape == (g.height, g.width)
    n = len(result.positions)
    assert n > 10 and result.positions.shape == (n, 2)
    lo, hi = np.array(g.origin), np.array(g.max_corner)
    assert np.all((result.positions >= lo) & (result.positions <= hi))
    assert result.edges.shape[1] == 2 and result.edges.max() < n
    grid = recorder.grid
    assert grid.entropy() == pytest.approx(grid.recompute_entropy(), abs=1e-6)

    # A query on the live road map with the recorder's checker (lazy validation).
    road_map = recorder.road_map
    checker = recorder.segment_checker()
    paths = {goal: road_map.find_path(0, goal, checker) for goal in range(1, 60)}
    found = {goal: path for goal, path in paths.items() if path is not None}
    assert found
    for goal, path in found.items():
        assert path.vertices[0] == 0 and path.vertices[-1] == goal and path.cost > 0
        assert all(checker(a, b) for a, b in zip(road_map.path_positions(path)[:-1],
                                                   road_map.path_positions(path)[1:]))

    # Views keep the recorder (and its world) alive.
    states_before = grid.states
    del result, recorder, road_map
    gc.collect()
    np.testing.assert_array_equal(grid.states, states_before)


def test_plotting_writes_png(tmp_path):
    result = srm.explore_tour("map2", 0.2, resolution=0.1)
    ax = plotting.plot_grid(result.states, result.geometry)
    plotting.plot_roadmap(result.positions, result.edges, ax)
    out = tmp_path / "roadmap.png"
    ax.figure.savefig(out, dpi=60)
    plotting.plt.close(ax.figure)
    data = out.read_bytes()
    assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"
