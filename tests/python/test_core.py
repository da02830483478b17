"""Core bindings: occupancy grid, map files, distance field, road map."""
import gc
import math

import numpy as np
import pytest

import srm


def ring_scan(x, y, radius, beams=90):
    scan = srm.LaserScan()
    scan.pose = srm.Pose2D(x, y, 0.0)
    scan.angle_min = 0.0
    scan.angle_increment = 2.0 * math.pi / beams
    scan.max_range = 8.0
    scan.ranges = np.full(beams, radius)
    return scan


@pytest.fixture
def grid():
    return srm.OccupancyGrid(srm.GridGeometry(resolution=0.1, origin=(0.0, 0.0), width=40, height=30))


def test_entropy_after_scans_equals_recomputed(grid):
    assert grid.entropy() == pytest.approx(40 * 30)  # every cell unknown: 1 bit
    for x, y, r in [(2.0, 1.5, 1.2), (2.2, 1.4, 0.9), (1.0, 1.0, 3.0)]:
        update = grid.integrate_scan(ring_scan(x, y, r))
        assert update.cells_updated > 0
    assert grid.scan_count == 3
    assert grid.entropy() == pytest.approx(grid.recompute_entropy(), rel=1e-12, abs=1e-9)
    assert grid.entropy() < 40 * 30


def test_states_shape_and_counts(grid):
    grid.integrate_scan(ring_scan(2.0, 1.5, 1.0))
    states = grid.states
    assert states.shape == (30, 40) and states.dtype == np.uint8
    for state in (srm.CellState.Free, srm.CellState.Occupied, srm.CellState.Unknown):
        assert np.count_nonzero(states == int(state)) == grid.count(state)
    assert grid.count(srm.CellState.Free) > 0 and grid.count(srm.CellState.Occupied) > 0
    # Row 0 is the bottom: the scan centre (2.0, 1.5) is cell (x=20, y=15).
    assert states[15, 20] == int(srm.CellState.Free)
    log_odds = grid.log_odds
    assert log_odds.shape == (30, 40) and log_odds.dtype == np.float32
    assert np.all(log_odds[states == int(srm.CellState.Occupied)] > 0)
    assert np.all(log_odds[states == int(srm.CellState.Unknown)] == 0)


def test_information_gain(grid):
    rays = srm.GainRays(beams=90, max_range=1.0)
    before = grid.information_gain((2.0, 1.5), rays)
    assert before > 0
    grid.integrate_scan(ring_scan(2.0, 1.5, 1.0))
    assert grid.information_gain((2.0, 1.5), rays) < before
    assert grid.information_gain((-5.0, -5.0), rays) == 0.0


def test_invalid_arguments_are_value_errors():
    with pytest.raises(ValueError, match="resolution"):
        srm.OccupancyGrid(srm.GridGeometry(resolution=0.0, width=4, height=4))
    with pytest.raises(srm.InvalidArgument):
        srm.DistanceField(srm.GridGeometry(resolution=0.1, width=4, height=4), -1.0)


def write_map(folder, rows, resolution="0.1", name="tiny"):
    """A map_server map: P5 PGM (rows top first) + YAML."""
    height, width = len(rows), len(rows[0])
    (folder / f"{name}.pgm").write_bytes(f"P5\n{width} {height}\n255\n".encode() + bytes(v for r in rows for v in r))
    yaml = (f"image: {name}.pgm\nresolution: {resolution}\norigin: [1.0, -2.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    path = folder / f"{name}.yaml"
    path.write_text(yaml)
    return path


def test_load_map(tmp_path):
    path = write_map(tmp_path, [[0, 254, 205], [254, 254, 0]])
    m = srm.load_map(path)
    assert m.geometry == srm.GridGeometry(resolution=0.1, origin=(1.0, -2.0), width=3, height=2)
    data = m.data
    assert data.dtype == np.int8
    # Row 0 of the array is the bottom row, i.e. the image's last row.
    np.testing.assert_array_equal(data, [[0, 0, 100], [100, 0, -1]])
    assert m.count(srm.CellState.Free) == 3
    grid = srm.OccupancyGrid.from_map(m)
    np.testing.assert_array_equal(grid.states, [[0, 0, 1], [1, 0, 2]])


def test_load_map_errors(tmp_path):
    missing = tmp_path / "missing.yaml"
    with pytest.raises(srm.FileError) as info:
        srm.load_map(missing)
    assert isinstance(info.value, OSError)
    assert str(missing) in str(info.value) and info.value.file == str(missing)

    bad = write_map(tmp_path, [[254]], resolution="-0.5", name="bad")
    with pytest.raises(OSError, match="resolution") as info:
        srm.load_map(bad)
    assert info.value.field == "resolution"


def test_distance_field_and_segment_checker():
    geometry = srm.GridGeometry(resolution=0.1, width=20, height=20)
    grid = srm.OccupancyGrid(geometry)
    for y in range(20):  # a wall at column 10
        grid.update_cell((10, y), True)
    field = srm.DistanceField.of_grid(grid, 1.0)
    d = field.distances
    assert d.shape == (20, 20) and d[5, 10] == 0.0 and d[5, 7] == pytest.approx(0.3)
    checker = srm.make_grid_segment_checker(grid, field, 0.15)
    del grid, field
    gc.collect()  # the checker keeps grid and field alive
    assert checker((0.25, 0.5), (0.25, 1.5))
    assert not checker((0.25, 0.5), (1.8, 0.5))


def test_road_map_arrays_and_path():
    road_map = srm.RoadMap()
    for p in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (3.0, 3.0)]:
        road_map.add_vertex(p)
    road_map.add_edge(0, 1)
    road_map.add_edge(1, 2)
    assert road_map.vertex_count() == 4 and road_map.edge_count() == 2
    np.testing.assert_array_equal(road_map.positions, [[0, 0], [1, 0], [1, 1], [3, 3]])
    np.testing.assert_array_equal(road_map.edges, [[0, 1], [1, 2]])
    path = road_map.find_path(0, 2)
    assert path.vertices == [0, 1, 2] and path.cost == pytest.approx(2.0)
    np.testing.assert_array_equal(road_map.path_positions(path), [[0, 0], [1, 0], [1, 1]])
    assert road_map.find_path(0, 3) is None
    with pytest.raises(ValueError):
        road_map.find_path(0, 99)
