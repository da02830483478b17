"""Matplotlib plots of grids, road maps and exploration runs (Agg backend: works without a display)."""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

# States 0 free, 1 occupied, 2 unknown.
_STATE_COLOURS = ListedColormap(["white", "black", "lightgrey"])


def plot_grid(states, geometry, ax=None):
    """Show a (height, width) state array (row 0 = bottom) in world coordinates [m]; returns the axes."""
    if ax is None:
        _, ax = plt.subplots()
    states = np.asarray(states)
    x0, y0 = geometry.origin
    x1, y1 = geometry.max_corner
    ax.imshow(states, cmap=_STATE_COLOURS, vmin=0, vmax=2, origin="lower", extent=(x0, x1, y0, y1),
              interpolation="nearest")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return ax


def plot_roadmap(positions, edges, ax, color="tab:blue"):
    """Draw road-map edges ((m, 2) vertex ids) and vertices ((n, 2) positions [m]); returns the axes."""
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if len(edges):
        ax.add_collection(LineCollection(positions[edges], colors=color, linewidths=0.8))
    ax.plot(positions[:, 0], positions[:, 1], ".", color=color, markersize=3)
    return ax


# ---------------------------------------------------------------------------------------------------------------
# Exploration runs

# Road-map vertex colours by label (as the C++ renderer): rooms blue, connections orange.
_LABEL_COLOURS = {0: "tab:blue", 1: "tab:orange"}


def _exploration_of(run):
    """The Exploration of ``run``: an Exploration, or a result of srm.explore() (``result.exploration``)."""
    exploration = getattr(run, "exploration", run)
    if not hasattr(exploration, "grid") or not hasattr(exploration, "road_map"):
        raise TypeError("expected an srm.Exploration or a result of srm.explore()")
    return exploration


def plot_trajectory(trajectory, ax, color="tab:green", linewidth=1.2, label=None):
    """Draw an executed trajectory ((n, 4): travel_time, x, y, yaw, or (n, 2) positions [m]), its start (circle)
    and end (square); returns the axes."""
    trajectory = np.asarray(trajectory, dtype=float)
    xy = trajectory[:, 1:3] if trajectory.ndim == 2 and trajectory.shape[1] == 4 else trajectory.reshape(-1, 2)
    if len(xy):
        ax.plot(xy[:, 0], xy[:, 1], "-", color=color, linewidth=linewidth, label=label)
        ax.plot(xy[0, 0], xy[0, 1], "o", color=color, markersize=5)
        ax.plot(xy[-1, 0], xy[-1, 1], "s", color=color, markersize=5)
    return ax


def plot_frontiers(frontiers, geometry, ax, color="red"):
    """Mark the cells of a FrontierResult's clusters; returns the axes."""
    res = geometry.resolution
    x0, y0 = geometry.origin
    for cluster in frontiers.clusters:
        cells = np.asarray(cluster.cells, dtype=float).reshape(-1, 2)
        if len(cells):
            ax.plot(x0 + (cells[:, 0] + 0.5) * res, y0 + (cells[:, 1] + 0.5) * res, "s", color=color,
                    markersize=1.5, markeredgewidth=0)
    return ax


def plot_exploration(run, ax=None, roadmap=True, frontiers=True, path=True, trajectory=True, title=None):
    """A run on its map: the partial map M_o, the road map G (vertices coloured by label: rooms blue, connections
    orange), frontier clusters (red), the executed trajectory (green), the current path (magenta) and the robot.
    ``run``: an :class:`srm.Exploration` or a result of :func:`srm.explore`. Returns the axes."""
    exploration = _exploration_of(run)
    grid = exploration.grid
    geometry = grid.geometry
    if ax is None:
        aspect = geometry.height / max(geometry.width, 1)
        _, ax = plt.subplots(figsize=(8, max(2.0, 8 * aspect)))
    plot_grid(grid.states, geometry, ax)
    if roadmap:
        road_map = exploration.road_map
        positions, edges = road_map.positions, road_map.edges
        if len(edges):
            ax.add_collection(LineCollection(positions[edges], colors="tab:blue", linewidths=0.4, alpha=0.5))
        labels = road_map.vertex_labels()
        for value, colour in _LABEL_COLOURS.items():
            mask = labels == value
            ax.plot(positions[mask, 0], positions[mask, 1], ".", color=colour, markersize=2.5)
    if frontiers:
        plot_frontiers(exploration.frontiers, geometry, ax)
    if trajectory:
        plot_trajectory(exploration.trajectory(), ax)
    if path:
        current = exploration.current_path
        if len(current):
            ax.plot(current[:, 0], current[:, 1], "-", color="magenta", linewidth=1.0)
    pose = exploration.pose
    radius = exploration.options.robot.radius
    ax.add_patch(plt.Circle((pose.x, pose.y), radius, color="tab:green", zorder=5))
    ax.plot([pose.x, pose.x + 2 * radius * np.cos(pose.yaw)], [pose.y, pose.y + 2 * radius * np.sin(pose.yaw)],
            "-", color="darkgreen", linewidth=1.5, zorder=6)
    x0, y0 = geometry.origin
    x1, y1 = geometry.max_corner
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    if title is None:
        options = exploration.options
        series = exploration.time_series()
        last = series[-1] if len(series) else None
        state = "" if exploration.done else ", running"
        title = (f"{exploration.world.name or 'world'} {options.strategy} seed {options.seed}: "
                 f"{last['path_length'] if last is not None else 0.0:.1f} m, "
                 f"{100 * (last['coverage'] if last is not None else 0.0):.1f} % covered{state}")
    ax.set_title(title, fontsize=9)
    return ax


def _runs(runs):
    """(label, ExplorationResult) pairs from a dict {label: result}, a list of results or of (label, result)."""
    if isinstance(runs, dict):
        items = list(runs.items())
    else:
        items = []
        for run in runs:
            if isinstance(run, tuple) and len(run) == 2:
                items.append(run)
            else:
                result = run.result if hasattr(run, "step") else run
                m = result.metrics
                items.append((f"{m.strategy} seed {m.seed}", result))
    return [(label, run.result if hasattr(run, "step") else run) for label, run in items]


_CURVES = {
    "coverage": ("coverage", 100.0, "coverage [%]"),
    "entropy": ("entropy", 1.0, "entropy H(M_o) [bits]"),
    "explored_area": ("explored_area", 1.0, "explored area [m²]"),
    "path_length": ("path_length", 1.0, "path length [m]"),
}


def plot_curves(runs, quantity="coverage", ax=None, time="mission_time"):
    """One curve per run of ``quantity`` ('coverage' [%], 'entropy', 'explored_area' or 'path_length') over
    ``time`` ('mission_time' or 'travel_time' [s]). ``runs``: results, Explorations, (label, result) pairs or a
    dict {label: result}. Returns the axes."""
    if quantity not in _CURVES:
        raise ValueError(f"quantity: '{quantity}' is not one of {', '.join(_CURVES)}")
    if time not in ("mission_time", "travel_time"):
        raise ValueError(f"time: '{time}' is not 'mission_time' or 'travel_time'")
    field, scale, ylabel = _CURVES[quantity]
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    for label, result in _runs(runs):
        series = result.time_series
        ax.plot(series[time], scale * series[field], label=label, linewidth=1.2)
    ax.set_xlabel(("mission" if time == "mission_time" else "travel") + " time [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    return ax


def plot_coverage_entropy(runs, time="mission_time", figsize=(11, 4)):
    """Coverage and entropy over mission time for several runs, side by side; returns the figure."""
    fig, (left, right) = plt.subplots(1, 2, figsize=figsize)
    plot_curves(runs, "coverage", left, time)
    plot_curves(runs, "entropy", right, time)
    fig.tight_layout()
    return fig


def plot_reference_tour(reference, ax, color="tab:purple"):
    """Draw a reference tour (srm.reference_tour()): its grid path and numbered viewpoints; returns the axes."""
    path = np.asarray(reference.path, dtype=float).reshape(-1, 2)
    if len(path):
        ax.plot(path[:, 0], path[:, 1], "--", color=color, linewidth=1.0)
    viewpoints = np.asarray(reference.viewpoints, dtype=float).reshape(-1, 2)
    ax.plot(viewpoints[:, 0], viewpoints[:, 1], "^", color=color, markersize=5)
    return ax


def save_run(run, path, dpi=100, **kwargs):
    """plot_exploration() of ``run`` written to ``path`` (PNG, ...); returns the path."""
    ax = plot_exploration(run, **kwargs)
    ax.figure.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(ax.figure)
    return path
