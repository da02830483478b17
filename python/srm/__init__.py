"""SRM toolkit in Python: semantic road maps for autonomous exploration.

A thin, Pythonic layer over the compiled module ``_srm`` (pybind11). Grids are numpy arrays of shape
(height, width) whose row 0 is the map's *bottom* row (y = 0, world y grows upward): plot them with
``origin="lower"``. Positions are metres, angles radians.

Errors: :class:`FileError` (an ``OSError``, with ``.file`` and ``.field``) for unreadable or malformed files,
:class:`InvalidArgument` (a ``ValueError``) for out-of-range parameters.
"""
from dataclasses import dataclass

import numpy as np

import _srm
from _srm import (  # noqa: F401  (re-exported value types and functions)
    CellState,
    EdgeValidity,
    Error,
    FileError,
    GainRays,
    GridGeometry,
    InvalidArgument,
    LabelMap,
    LaserConfig,
    LaserScan,
    MapFile,
    MapMetadata,
    MapMode,
    PlaceType,
    Pose2D,
    RenderedMap,
    RoadMapParams,
    RoadMapPath,
    ScanUpdate,
    ScriptedTourOptions,
    SensorModel,
    TourRecorderOptions,
    embedded_map_names,
    save_map,
)

__all__ = [
    "CellState", "EdgeValidity", "Error", "FileError", "GainRays", "GridGeometry", "InvalidArgument", "LabelMap",
    "LaserConfig", "LaserScan", "MapFile", "MapMetadata", "MapMode", "PlaceType", "Pose2D", "RenderedMap",
    "RoadMapParams", "RoadMapPath", "ScanUpdate", "ScriptedTourOptions", "SensorModel", "TourRecorderOptions",
    "OccupancyGrid", "DistanceField", "RoadMap", "World", "Laser", "ScriptedTour", "TourRecorder", "TourResult",
    "embedded_map_names", "load_map", "save_map", "render_map", "make_grid_segment_checker", "explore_tour",
]


class _Wrapper:
    """Holds a ``_srm`` object in ``_internal``; unknown attributes are looked up on it."""

    @classmethod
    def _wrap(cls, internal):
        obj = cls.__new__(cls)
        obj._internal = internal
        return obj

    def __getattr__(self, name):
        if name == "_internal":
            raise AttributeError(name)
        return getattr(self._internal, name)


class OccupancyGrid(_Wrapper):
    """Log-odds occupancy grid with incrementally kept entropy [bits]."""

    def __init__(self, geometry, sensor_model=None):
        self._internal = _srm._OccupancyGrid(geometry, sensor_model or SensorModel())

    @classmethod
    def from_map(cls, map_file, sensor_model=None):
        return cls._wrap(_srm._OccupancyGrid.from_map(map_file, sensor_model or SensorModel()))

    @property
    def states(self):
        """uint8 (height, width), row 0 = bottom: 0 free, 1 occupied, 2 unknown (a copy)."""
        return self._internal.states()

    @property
    def log_odds(self):
        """float32 (height, width), row 0 = bottom (a copy)."""
        return self._internal.log_odds()

    def count(self, state):
        return self._internal.count(CellState(state))


class DistanceField(_Wrapper):
    """Exact (truncated) distance field [m] of an occupancy grid's Occupied cells."""

    def __init__(self, geometry, max_distance):
        self._internal = _srm._DistanceField(geometry, max_distance)

    @classmethod
    def of_grid(cls, grid, max_distance):
        field = cls(grid.geometry, max_distance)
        field._internal.compute_from_grid(_unwrap(grid))
        return field

    @property
    def distances(self):
        """float64 (height, width) [m], row 0 = bottom."""
        return self._internal.distances()


class RoadMap(_Wrapper):
    """The semantic road map G: vertices with positions, undirected edges."""

    def __init__(self):
        self._internal = _srm._RoadMap()

    @classmethod
    def load(cls, path):
        return cls._wrap(_srm._RoadMap.load(str(path)))

    @property
    def positions(self):
        """float64 (n, 2) vertex positions [m]."""
        return self._internal.positions()

    @property
    def edges(self):
        """int64 (m, 2) vertex ids, u < v."""
        return self._internal.edges()

    def __len__(self):
        return self._internal.vertex_count()

    def find_path(self, start, goal, checker=None):
        """Lazy A* from vertex ``start`` to ``goal``; edges are validated with ``checker``
        (see :func:`make_grid_segment_checker`). Returns a :class:`RoadMapPath` or None."""
        return self._internal.find_path(start, goal, checker)

    def path_positions(self, path):
        """float64 (k, 2) positions of a :class:`RoadMapPath`'s vertices."""
        return self.positions[np.asarray(path.vertices, dtype=np.int64)]


class World(_Wrapper):
    """Ground truth for simulation: a map, an optional label layer, a name and a start pose."""

    def __init__(self, map_file, labels=None, name="", start=None):
        self._internal = _srm._World(map_file, labels, name, start)

    @classmethod
    def load(cls, map_yaml, labels_yaml=""):
        return cls._wrap(_srm._World.load(str(map_yaml), str(labels_yaml)))

    @classmethod
    def from_rendered(cls, rendered):
        """The world of a :class:`RenderedMap` (map, labels, name, start)."""
        return cls(rendered.map, rendered.labels, rendered.name, rendered.start)

    @property
    def obstacle_mask(self):
        """bool (height, width), row 0 = bottom."""
        return self._internal.obstacle_mask()


class Laser(_Wrapper):
    """Simulated 2D lidar; equal seeds give equal scans."""

    def __init__(self, config=None, seed=1):
        self._internal = _srm._Laser(config or LaserConfig(), seed)

    def scan(self, world, pose):
        return self._internal.scan(_unwrap(world), _pose(pose))

    def cast_ray(self, world, origin, angle):
        return self._internal.cast_ray(_unwrap(world), origin, angle)


class ScriptedTour(_Wrapper):
    """A fixed, deterministic tour of a world, visiting every reachable region."""

    def __init__(self, world, start=None, options=None):
        options = options or ScriptedTourOptions()
        if start is None:
            self._internal = _srm._ScriptedTour(_unwrap(world), options)
        else:
            self._internal = _srm._ScriptedTour(_unwrap(world), _pose(start), options)

    @property
    def poses(self):
        """float64 (k, 3): x, y, yaw of the scan poses."""
        return self._internal.poses()

    @property
    def path(self):
        """float64 (k, 2): the path polyline [m]."""
        return self._internal.path()


class TourRecorder(_Wrapper):
    """Replays a tour step by step: scan, grid, distance field, road map. Keeps ``world`` alive."""

    def __init__(self, world, tour, options=None):
        self._world = world
        self._internal = _srm._TourRecorder(_unwrap(world), _unwrap(tour), options or TourRecorderOptions())

    @property
    def grid(self):
        """The partial occupancy grid (a live view: it changes as the recorder steps)."""
        return OccupancyGrid._wrap(self._internal.grid())

    @property
    def road_map(self):
        """The road map (a live view)."""
        return RoadMap._wrap(self._internal.road_map())

    @property
    def pose(self):
        return self._internal.pose()

    @property
    def steps_done(self):
        return self._internal.steps_done()

    @property
    def fraction(self):
        return self._internal.fraction()

    @property
    def done(self):
        return self._internal.done()


def _unwrap(obj):
    return obj._internal if isinstance(obj, _Wrapper) else obj


def _pose(pose):
    if isinstance(pose, Pose2D):
        return pose
    x, y, *yaw = pose
    return Pose2D(float(x), float(y), float(yaw[0]) if yaw else 0.0)


def load_map(path):
    """Load a map_server map (YAML + PGM/PNG). ``.data`` is int8 (height, width), row 0 = bottom.
    Raises :class:`FileError` naming the file (and field)."""
    return _srm.load_map(str(path))


def render_map(name, resolution=0.05):
    """Render an embedded map (see :func:`embedded_map_names`) into a :class:`RenderedMap`."""
    return _srm.render_embedded_map(name, resolution=resolution)


def make_grid_segment_checker(grid, distance_field, robot_radius):
    """Segment checker of a disc robot on a grid; keeps the grid and field alive."""
    return _srm.make_grid_segment_checker(_unwrap(grid), _unwrap(distance_field), robot_radius)


@dataclass
class TourResult:
    """What :func:`explore_tour` returns: numpy arrays plus the recorder for further queries."""

    states: np.ndarray      # uint8 (height, width), row 0 = bottom
    geometry: GridGeometry
    positions: np.ndarray   # float64 (n, 2) road-map vertices [m]
    edges: np.ndarray       # int64 (m, 2)
    pose: Pose2D
    recorder: TourRecorder


def explore_tour(name, fraction, resolution=0.05, options=None):
    """Replay the scripted tour of embedded map ``name`` up to ``fraction`` (0..1) of its poses."""
    world = World.from_rendered(render_map(name, resolution))
    recorder = TourRecorder(world, ScriptedTour(world), options)
    recorder.run_to(fraction)
    grid, road_map = recorder.grid, recorder.road_map
    return TourResult(grid.states, grid.geometry, road_map.positions, road_map.edges, recorder.pose, recorder)
