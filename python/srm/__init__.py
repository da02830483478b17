"""SRM toolkit in Python: semantic road maps for autonomous exploration.

A thin, Pythonic layer over the compiled module ``_srm`` (pybind11). Grids are numpy arrays of shape
(height, width) whose row 0 is the map's *bottom* row (y = 0, world y grows upward): plot them with
``origin="lower"``. Positions are metres, angles radians.

Exploration: ``srm.explore("map4", strategy="srm", seed=1)`` runs a whole exploration and returns an
:class:`ExplorationResult` (``.metrics``, ``.time_series`` structured array, ``.trajectory`` (n, 4)); an
:class:`Exploration` steps one decision at a time. :func:`reference_tour` gives the full-knowledge reference tour,
:func:`geometric_labels` a room segmentation, :class:`FrontierDetector` the frontier detectors;
:mod:`srm.plotting` draws runs and their curves.

Errors: :class:`FileError` (an ``OSError``, with ``.file`` and ``.field``) for unreadable or malformed files,
:class:`InvalidArgument` (a ``ValueError``) for out-of-range parameters; messages about options name the field
(C++ name, then the Python one: ``... (Python: robot.max_speed)``).
"""
from dataclasses import dataclass

import numpy as np

import _srm
from _srm import (  # noqa: F401  (re-exported value types and functions)
    CellState,
    Connectivity,
    DecisionRecord,
    EdgeValidity,
    Error,
    ExplorationMetrics,
    ExplorationOptions,
    ExplorationResult,
    FileError,
    FrontierCluster,
    FrontierMethod,
    FrontierOptions,
    FrontierResult,
    FrontierStats,
    GainRays,
    GeometricLabellerOptions,
    GridGeometry,
    InvalidArgument,
    LabelMap,
    LaserConfig,
    LaserScan,
    MapFile,
    MapMetadata,
    MapMode,
    ReferenceTourOptions,
    ReferenceTour,
    PathQueryOptions,
    PathQueryResult,
    PlaceLabel,
    PlaceType,
    Pose2D,
    ReopenPolicy,
    RenderedMap,
    RoadMapParams,
    RoadMapPath,
    RobotModel,
    ScanUpdate,
    ScriptedTourOptions,
    SensorModel,
    TourRecorderOptions,
    embedded_map_names,
    frontier_method_name,
    save_map,
    strategy_names,
    tour_length,
    tsp_order,
    write_decisions_csv,
    write_metrics_json,
    write_time_series_csv,
    write_trajectory_csv,
)

__all__ = [
    "CellState", "EdgeValidity", "Error", "FileError", "GainRays", "GridGeometry", "InvalidArgument", "LabelMap",
    "LaserConfig", "LaserScan", "MapFile", "MapMetadata", "MapMode", "PlaceType", "Pose2D", "RenderedMap",
    "RoadMapParams", "RoadMapPath", "ScanUpdate", "ScriptedTourOptions", "SensorModel", "TourRecorderOptions",
    "OccupancyGrid", "DistanceField", "RoadMap", "World", "Laser", "ScriptedTour", "TourRecorder", "TourResult",
    "embedded_map_names", "load_map", "save_map", "render_map", "make_grid_segment_checker", "explore_tour",
    # exploration
    "Connectivity", "DecisionRecord", "ExplorationMetrics", "ExplorationOptions", "ExplorationResult", "Exploration",
    "RobotModel", "explore", "world_of", "default_start", "exploration_start", "count_trajectory_collisions",
    "strategy_names",
    "tsp_order", "tour_length", "write_metrics_json", "write_time_series_csv", "write_trajectory_csv",
    "write_decisions_csv",
    # reference tour
    "ReferenceTourOptions", "ReferenceTour", "reference_tour", "reachable_free_cells", "reachable_placement_cells",
    "reachable_free_area", "grid_path_distances",
    # frontiers and semantics
    "FrontierCluster", "FrontierMethod", "FrontierOptions", "FrontierResult", "FrontierStats", "ReopenPolicy",
    "FrontierDetector", "frontier_method_name", "GeometricLabellerOptions", "PlaceLabel", "GeometricLabeller",
    "GroundTruthLabeller", "geometric_labels", "classify_regions",
    # one path query
    "PathQueryOptions", "PathQueryResult", "plan_path",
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


# ---------------------------------------------------------------------------------------------------------------
# Exploration


def world_of(map_name_or_world, resolution=0.05):
    """A :class:`World` from a world, an embedded map name (rendered at ``resolution``, with its labels and start),
    a :class:`RenderedMap` or a map_server YAML path."""
    if isinstance(map_name_or_world, World):
        return map_name_or_world
    if isinstance(map_name_or_world, RenderedMap):
        return World.from_rendered(map_name_or_world)
    name = str(map_name_or_world)
    if _srm.is_embedded_map(name):
        return World.from_rendered(render_map(name, resolution))
    if name.endswith((".yaml", ".yml")):
        return World.load(name)
    raise InvalidArgument(f"map: '{name}' is neither an embedded map ({', '.join(embedded_map_names())}) "
                          "nor a map_server .yaml file")


def _options(options, kwargs):
    """ExplorationOptions from ``options`` (copied) with the keyword arguments set on it (unknown names raise
    TypeError)."""
    if options is None:
        return ExplorationOptions(**kwargs)
    options = options.copy()
    for name, value in kwargs.items():
        if name.startswith("_") or not hasattr(options, name) or callable(getattr(options, name)):
            raise TypeError(f"ExplorationOptions has no field '{name}'")
        setattr(options, name, value)
    return options


class Exploration(_Wrapper):
    """An exploration of a simulated world (paper Sec. IV and V): ``step()`` takes one decision and executes its
    path, ``run()`` steps until the end. Keeps ``world`` alive. Equal worlds, options and seeds give equal
    trajectories.

    ``Exploration(world, options=None, **fields)``: ``fields`` are :class:`ExplorationOptions` fields set on top of
    ``options`` (e.g. ``Exploration(world, strategy="nearest", seed=3)``). Raises :class:`InvalidArgument` naming
    the field for invalid options, an unknown strategy, planner or labeller, or a bad start."""

    def __init__(self, world, options=None, **fields):
        self.world = world_of(world)
        self._internal = _srm._Exploration(_unwrap(self.world), _options(options, fields))

    def step(self):
        """One decision and the execution of its path; False once the run has ended."""
        return self._internal.step()

    def run(self, on_decision=None):
        """Step until the end; ``on_decision(exploration)`` is called after every decision. Returns the
        :class:`ExplorationResult`."""
        callback = None if on_decision is None else (lambda: on_decision(self))
        result = self._internal.run(callback)
        result.world = self.world
        return result

    @property
    def result(self):
        """What was recorded so far (an :class:`ExplorationResult` copy; final once ``done``)."""
        return self._internal.result

    @property
    def grid(self):
        """The partial map M_o (a snapshot :class:`OccupancyGrid`)."""
        return OccupancyGrid._wrap(self._internal.grid())

    @property
    def road_map(self):
        """The road map G (a snapshot :class:`RoadMap`)."""
        return RoadMap._wrap(self._internal.road_map())

    @property
    def frontiers(self):
        """:class:`FrontierResult` of the last detection (a copy)."""
        return self._internal.frontiers()

    @property
    def current_path(self):
        """float64 (k, 2): the path being (or last) followed [m]."""
        return self._internal.current_path()

    def trajectory(self):
        """float64 (n, 4): travel_time [s], x [m], y [m], yaw [rad]."""
        return self._internal.trajectory()

    def time_series(self):
        """Structured float64 array (see :attr:`ExplorationResult.time_series`)."""
        return self._internal.time_series()

    def reachable_cells(self):
        """bool (height, width): the reachable free cells of the ground truth (coverage denominator)."""
        return self._internal.reachable_cells()

    def __iter__(self):
        """Iterate over the decisions: ``for e in exploration: ...`` steps until the end, yielding itself."""
        while self.step():
            yield self


def explore(map_name_or_world, strategy=None, seed=None, resolution=0.05, options=None, on_decision=None, **fields):
    """Run a whole exploration and return its :class:`ExplorationResult`.

    ``map_name_or_world``: an embedded map name (rendered at ``resolution`` m/cell), a :class:`World`, a
    :class:`RenderedMap` or a map_server YAML path. ``strategy`` ('srm', 'nearest', 'maxent', 'combined') and
    ``seed``: None keeps the value of ``options`` (default 'srm' and 1). ``options`` (an
    :class:`ExplorationOptions`) and ``fields`` (its fields by name, e.g. ``planner="grid"``) set the rest.
    ``on_decision(exploration)`` is called after every decision. The result carries the run as
    ``result.exploration`` (final map, road map, frontiers; for :mod:`srm.plotting`) and the world as
    ``result.world``. Raises :class:`InvalidArgument` naming the field for invalid options."""
    if strategy is not None:
        fields["strategy"] = strategy
    if seed is not None:
        fields["seed"] = seed
    exploration = Exploration(world_of(map_name_or_world, resolution), options, **fields)
    result = exploration.run(on_decision)
    result.exploration = exploration
    return result


def default_start(world, robot_radius=0.2):
    """The start of a world without one: the free cell nearest the centre of the largest region where the robot
    fits (yaw 0)."""
    return _srm.default_start(_unwrap(world_of(world)), robot_radius)


def exploration_start(world, options=None, **fields):
    """The start pose of an exploration of ``world`` with ``options`` (an :class:`ExplorationOptions`, ``fields`` its
    fields by name): ``options.start``, else the world's start, else :func:`default_start` for the radius the road
    map grows with. This is where ``srm explore`` and :func:`explore` start."""
    options = _settings(ExplorationOptions, options, fields)
    return _srm.exploration_start(_unwrap(world_of(world)), options)


def count_trajectory_collisions(world, trajectory, radius=0.2, step=0.01):
    """Motions of ``trajectory`` (an :class:`ExplorationResult` or an (n, 4) array) overlapping the world's
    obstacles, checked every ``step`` m with a disc of ``radius`` m."""
    return _srm.count_trajectory_collisions(_unwrap(world_of(world)), trajectory, radius, step)


# ---------------------------------------------------------------------------------------------------------------
# Reference tour


def _settings(cls, options, fields):
    """``options`` (an instance of ``cls``) or ``cls(**fields)``; not both."""
    if options is None:
        return cls(**fields)
    if fields:
        raise TypeError(f"give either a {cls.__name__} or its fields by name, not both")
    return options


def _position(p):
    if isinstance(p, Pose2D):
        return (p.x, p.y)
    x, y, *_ = p
    return (float(x), float(y))


def reference_tour(world, start=None, options=None, **fields):
    """The reference tour (full-knowledge reference path): an :class:`ReferenceTour` with ``tour_length`` [m],
    ``viewpoints`` (k, 2), ``path`` (m, 2), ``coverage`` and ``seen`` (height, width).

    ``start``: a position, a pose or None (the world's start, else :func:`default_start`). ``options`` an
    :class:`ReferenceTourOptions`, ``fields`` its fields by name (e.g. ``coverage_target=0.95``)."""
    world = world_of(world)
    options = _settings(ReferenceTourOptions, options, fields)
    if start is None:
        start = exploration_start(world)
    return _srm.compute_reference_tour(_unwrap(world), _position(start), options)


def reachable_free_cells(world, start, robot_radius=0.2):
    """bool (height, width): free cells observable from places the robot can drive to from ``start``."""
    return _srm.reachable_free_cells(_unwrap(world_of(world)), _position(start), robot_radius)


def reachable_placement_cells(world, start, robot_radius=0.2):
    """bool (height, width): cells where the robot fits, 8-connected to ``start``'s cell."""
    return _srm.reachable_placement_cells(_unwrap(world_of(world)), _position(start), robot_radius)


def reachable_free_area(world, start, robot_radius=0.2):
    """Area of :func:`reachable_free_cells` [m^2]."""
    return _srm.reachable_free_area(_unwrap(world_of(world)), _position(start), robot_radius)


def grid_path_distances(geometry, passable, source):
    """float64 (height, width): 8-connected grid distances [m] from cell ``source`` = (x, y) over the bool
    (height, width) array ``passable``; inf where unreachable."""
    return _srm.grid_path_distances(geometry, np.asarray(passable, dtype=bool), tuple(int(v) for v in source))


# ---------------------------------------------------------------------------------------------------------------
# Frontier detection and semantic labels


def _frontier_method(method):
    if isinstance(method, FrontierMethod):
        return method
    names = {frontier_method_name(m): m for m in FrontierMethod.__members__.values()}
    names["wavefront"] = FrontierMethod.Wavefront
    try:
        return names[str(method)]
    except KeyError:
        raise InvalidArgument(f"frontier method: unknown '{method}' (known: {', '.join(sorted(names))})") from None


class FrontierDetector(_Wrapper):
    """A frontier detector: ``method`` 'srm' (Alg. 2, pruned), 'srm-unpruned', 'wfd' or 'naive' (or a
    :class:`FrontierMethod`); ``options`` a :class:`FrontierOptions`, ``fields`` its fields by name. Keeps state
    between calls: use one per grid and road map."""

    def __init__(self, method="srm", options=None, **fields):
        options = _settings(FrontierOptions, options, fields)
        self._internal = _srm.create_frontier_detector(_frontier_method(method), options)

    def detect(self, grid, road_map=None, robot=(0.0, 0.0)):
        """The :class:`FrontierResult` of ``grid``. The SRM detector casts rays from ``road_map``'s vertices
        (and writes their open flags and gains); WFD starts at ``robot``."""
        road_map = road_map if road_map is not None else RoadMap()
        return self._internal.detect(_unwrap(grid), _unwrap(road_map), _position(robot))


class GroundTruthLabeller(_Wrapper):
    """Labels from a ground-truth :class:`LabelMap` for the places observed Free (``update(grid)``)."""

    def __init__(self, labels, misclassification_rate=0.0, seed=1):
        self._internal = _srm._GroundTruthLabeller(labels, misclassification_rate, seed)

    def update(self, grid):
        self._internal.update(_unwrap(grid))

    def label_at(self, position):
        """:class:`PlaceLabel` of a position, or None."""
        return self._internal.label_at(_position(position))


class GeometricLabeller(_Wrapper):
    """Room segmentation and room / connection classification from the occupancy grid alone."""

    def __init__(self, options=None, **fields):
        self._internal = _srm._GeometricLabeller(_settings(GeometricLabellerOptions, options, fields))

    def update(self, grid):
        self._internal.update(_unwrap(grid))

    def segment(self, grid):
        """Segment ``grid`` now (whatever ``update_every`` says)."""
        self._internal.segment(_unwrap(grid))

    def label_at(self, position):
        """:class:`PlaceLabel` of a position, or None."""
        return self._internal.label_at(_position(position))

    @property
    def labels(self):
        """The current segmentation, a :class:`LabelMap` (``cells`` uint16 (height, width), ``regions``)."""
        return self._internal.labels()


def _grid(grid):
    if isinstance(grid, MapFile):
        return OccupancyGrid.from_map(grid)
    if isinstance(grid, RenderedMap):
        return OccupancyGrid.from_map(grid.map)
    return grid


def geometric_labels(grid, options=None, **fields):
    """Segment an :class:`OccupancyGrid` (or a :class:`MapFile` / :class:`RenderedMap`) into rooms and
    connections with the :class:`GeometricLabeller`; returns the :class:`LabelMap`."""
    labeller = GeometricLabeller(options, **fields)
    labeller.segment(_grid(grid))
    return labeller.labels


def classify_regions(grid, regions, options=None):
    """Room or connection for each region of the segmentation ``regions`` (a :class:`LabelMap`), by the
    geometric labeller's shape rule on ``grid``; returns a list of :class:`RegionInfo`."""
    return _srm.classify_regions(_unwrap(_grid(grid)), regions, options or GeometricLabellerOptions())


# ---------------------------------------------------------------------------------------------------------------
# One path query


def plan_path(grid, start, goal, options=None, resolution=0.05, **fields):
    """Plan one path with the SRM planner (standalone, growing its own road map) or an OMPL planner, in the
    exploration loop's planning setup, and optionally refine it with CEM.

    ``grid``: an :class:`OccupancyGrid` (a partial map: Occupied cells are obstacles, Unknown is free), a
    :class:`MapFile` or :class:`RenderedMap` (a known map), or an embedded map's name (rendered at ``resolution``).
    ``start``, ``goal``: positions [m] (or poses). ``options`` a :class:`PathQueryOptions`, or its fields by name:
    ``planner`` ('srm', 'rrtstar', 'rrtconnect', 'rrt', 'prmstar'), ``robot_radius``, ``margin``,
    ``planning_time``, ``iterations``, ``seed``, ``optimize`` (CEM), ``lambda_``, ``cem_iterations``,
    ``cem_samples``, ``optimization_time``. Returns a :class:`PathQueryResult`: ``solved``, ``path`` (N, 2),
    ``length``, ``information_before`` / ``information_after`` (with ``optimize``), the times. Raises
    InvalidArgument for bad options or a start / goal outside the grid or where the robot does not fit."""
    options = _settings(PathQueryOptions, options, fields)
    if isinstance(grid, str):
        grid = render_map(grid, resolution)
    return _srm.plan_path(_unwrap(_grid(grid)), _position(start), _position(goal), options)
