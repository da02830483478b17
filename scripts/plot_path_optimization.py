#!/usr/bin/python3
"""The paper's Fig. 9 from one case written by bench_path_optimization --figure-dir DIR.

  /usr/bin/python3 scripts/plot_path_optimization.py DIR [OUT_A.png] [OUT_B.png]

(a) the sparse road-map path (blue), OMPL's shortest path satisfying the constraints (black), NLopt's (green, dashed)
    and CEM's informative path (red) over the partial map (white free, black occupied, grey unknown; the ground-truth
    walls that are still unknown in light grey-blue);
(b) CEM's objective C (best exact reward) against its iterations, with the input's, the shortest path's and NLopt's
    final reward for reference.

Defaults: docs/figures/fig9a_paths.png and docs/figures/fig9b_convergence.png.
"""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"input": "#1f5fd6", "shortcut": "black", "nlopt": "#2a9d3a", "cem": "#d62020"}
LABELS = {
    "input": "sparse path $\\hat{P}$ (road map)",
    "shortcut": "shortest path (PathSimplifier)",
    "nlopt": "NLopt (COBYLA)",
    "cem": "CEM (ours)",
}


def read_meta(path):
    meta = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.strip().partition(" ")
            try:
                meta[key] = float(value)
            except ValueError:
                meta[key] = value
    return meta


def read_cells(lines):
    codes = {".": 0, "#": 1, "?": 2}
    return np.array([[codes[ch] for ch in row.rstrip("\n")] for row in lines], dtype=np.uint8)


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    case_dir = argv[1]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out_a = argv[2] if len(argv) > 2 else os.path.join(root, "docs", "figures", "fig9a_paths.png")
    out_b = argv[3] if len(argv) > 3 else os.path.join(root, "docs", "figures", "fig9b_convergence.png")
    for out in (out_a, out_b):
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)

    meta = read_meta(os.path.join(case_dir, "case_meta.txt"))
    with open(os.path.join(case_dir, "case_grid.txt")) as f:
        grid = read_cells(f.readlines())
    with open(os.path.join(case_dir, "case_truth.txt")) as f:
        header = f.readline().split()
        truth = read_cells(f.readlines())
    if truth.shape != grid.shape or int(header[0]) != grid.shape[1]:
        print("ground truth and partial map differ in size; drawing the partial map only", file=sys.stderr)
        truth = None

    paths = {}
    with open(os.path.join(case_dir, "case_paths.csv")) as f:
        for row in csv.DictReader(f):
            paths.setdefault(row["method"], []).append((float(row["x"]), float(row["y"])))
    paths = {k: np.array(v) for k, v in paths.items()}
    convergence = {}
    with open(os.path.join(case_dir, "case_convergence.csv")) as f:
        for row in csv.DictReader(f):
            convergence.setdefault(row["method"], []).append((int(row["iteration"]), float(row["best_reward"])))

    res, ox, oy = meta["resolution"], meta["origin_x"], meta["origin_y"]
    h, w = grid.shape
    rgb = np.empty((h, w, 3))
    rgb[grid == 0] = (1.0, 1.0, 1.0)
    rgb[grid == 1] = (0.0, 0.0, 0.0)
    rgb[grid == 2] = (0.72, 0.72, 0.72)
    if truth is not None:
        rgb[(grid == 2) & (truth == 1)] = (0.50, 0.56, 0.66)
    extent = (ox, ox + w * res, oy, oy + h * res)

    # (a) the paths on the partial map
    fig, ax = plt.subplots(figsize=(7.0, 6.0), dpi=150)
    ax.imshow(rgb, origin="lower", extent=extent, interpolation="nearest")
    for method, style, width in (("input", "-", 1.6), ("shortcut", "-", 2.0), ("nlopt", "--", 1.8), ("cem", "-", 2.4)):
        if method not in paths:
            continue
        p = paths[method]
        info = meta.get(method + "_information", float("nan"))
        length = meta.get(method + "_length", float("nan"))
        ax.plot(p[:, 0], p[:, 1], style, color=COLORS[method], lw=width,
                label="%s: I %.0f bits, l %.1f m" % (LABELS[method], info, length), zorder=3)
        if method == "input":
            ax.plot(p[1:-1, 0], p[1:-1, 1], "o", color=COLORS[method], ms=3, zorder=3)
    start, goal = paths["input"][0], paths["input"][-1]
    ax.plot(*start, "o", color="#ff9900", ms=9, mec="black", zorder=4, label="start")
    ax.plot(*goal, "*", color="#ff9900", ms=14, mec="black", zorder=4, label="goal")
    allp = np.vstack(list(paths.values()))
    margin = 3.0
    ax.set_xlim(max(extent[0], allp[:, 0].min() - margin), min(extent[1], allp[:, 0].max() + margin))
    ax.set_ylim(max(extent[2], allp[:, 1].min() - margin), min(extent[3], allp[:, 1].max() + margin))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("(a) %s at %.0f %% of the tour, path %d: lambda = %g /m"
                 % (meta.get("map", "?"), 100 * meta.get("fraction", 0), int(meta.get("case", -1)),
                    meta.get("lambda", float("nan"))), fontsize=10)
    ax.legend(loc="best", fontsize=7, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(out_a)
    plt.close(fig)

    # (b) the objective against CEM's iterations
    fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=150)
    if "cem" in convergence:
        it, c = zip(*([(0, meta["input_reward"])] + convergence["cem"]))
        ax.plot(it, c, "o-", color=COLORS["cem"], lw=2, ms=4, label="CEM: best C after each iteration")
    ax.axhline(meta["input_reward"], color=COLORS["input"], ls=":", lw=1.5, label="sparse path $\\hat{P}$")
    ax.axhline(meta["shortcut_reward"], color=COLORS["shortcut"], ls="-.", lw=1.5, label="shortest path")
    ax.axhline(meta["nlopt_reward"], color=COLORS["nlopt"], ls="--", lw=1.5,
               label="NLopt final (%d evaluations)" % len(convergence.get("nlopt", [])))
    ax.set_xlabel("CEM iteration")
    ax.set_ylabel("objective C = -I exp(-lambda l) [bits] (lower is better)")
    ax.set_title("(b) objective against iterations", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_b)
    plt.close(fig)
    print("wrote", out_a, "and", out_b)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
