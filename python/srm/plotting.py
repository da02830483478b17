"""Matplotlib plots of grids and road maps (Agg backend: works without a display)."""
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
