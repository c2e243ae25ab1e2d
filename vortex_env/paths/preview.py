"""A matplotlib preview of a coverage path (matplotlib is imported only when plotting)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .coverage import DETOUR_SEPARATOR, CoveragePath
from .obstacles import parse_obstacles
from .trajectory import LABEL_PAUSE, LABEL_SCAN, Trajectory

#: colour of each segment kind (others grey)
KIND_COLOURS = {
    "scan": "tab:green", "approach": "tab:blue", "align": "tab:cyan", "overrun": "tab:orange",
    "runout": "tab:purple", "return": "tab:red", "shift": "tab:blue",
}
#: line widths of scan and other segments [pt]
SCAN_LINEWIDTH, OTHER_LINEWIDTH = 2.5, 1.0
#: cells per metre of the grid the inflated-obstacle outline is contoured on [1/m]
CONTOUR_CELLS_PER_METRE = 200
#: marker size of trajectory points [pt^2] and font size of waypoint names [pt]
POINT_SIZE, NAME_FONTSIZE = 2.0, 6
#: opacity of the trajectory points drawn under the segments [-]
TRAJECTORY_ALPHA = 0.4
#: size of a figure made by ``plot_path`` itself [in]
PREVIEW_FIGSIZE = (8.0, 4.0)


def plot_path(path: CoveragePath, ax: Any = None, trajectory: Trajectory | None = None) -> Any:
    """Draw the area, obstacles (solid) with their inflation (dashed), the segments coloured
    by kind (scan stretches thick, detours dotted), the named waypoints and, optionally, the
    trajectory points (scan green, pause red, others grey). Returns the axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=PREVIEW_FIGSIZE, layout="constrained")
    area = np.vstack([path.corners, path.corners[:1]])
    ax.plot(area[:, 0], area[:, 1], color="0.6", linestyle="--", linewidth=OTHER_LINEWIDTH,
            label="scan area")
    for shape in parse_obstacles(path.obstacles):
        outline = shape.outline()
        ax.fill(outline[:, 0], outline[:, 1], color="0.3", alpha=0.5)
        lo, hi = shape.bbox()
        pad = path.inflate_radius * 1.5
        n = max(int(((hi - lo).max() + 2 * pad) * CONTOUR_CELLS_PER_METRE), 2)
        gx, gy = np.meshgrid(np.linspace(lo[0] - pad, hi[0] + pad, n),
                             np.linspace(lo[1] - pad, hi[1] + pad, n))
        d = shape.distance(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
        if path.inflate_radius > 0:
            ax.contour(gx, gy, d, levels=[path.inflate_radius], colors="0.3",
                       linestyles="dashed", linewidths=OTHER_LINEWIDTH)
    seen = set()
    for i, kind in enumerate(path.kinds):
        seg = path.waypoints[i : i + 2]
        label = f"{kind} (detour)" if path.detour[i] else kind
        ax.plot(seg[:, 0], seg[:, 1], color=KIND_COLOURS.get(kind, "0.5"),
                linewidth=SCAN_LINEWIDTH if path.scan_segments[i] else OTHER_LINEWIDTH,
                linestyle=":" if path.detour[i] else "-",
                label=label if label not in seen else None)
        seen.add(label)
    ax.plot(path.waypoints[:, 0], path.waypoints[:, 1], "k.", markersize=3)
    for (x, y), name in zip(path.waypoints, path.names, strict=True):
        if DETOUR_SEPARATOR in name:
            continue  # intermediate detour vertices: unnamed, they would overlap
        ax.annotate(name, (x, y), fontsize=NAME_FONTSIZE, xytext=(2, 2),
                    textcoords="offset points")
    if trajectory is not None:
        colours = np.where(trajectory.labels == LABEL_SCAN, "tab:green",
                           np.where(trajectory.labels == LABEL_PAUSE, "tab:red", "0.5"))
        ax.scatter(trajectory.points[:, 0], trajectory.points[:, 1], s=POINT_SIZE, c=colours,
                   zorder=0, alpha=TRAJECTORY_ALPHA)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{path.pattern} path: {path.length:g} × {path.width:g} m, zeta {path.zeta:g} m")
    # outside the axes: inside, it hides the end of a thin strip such as the paper's sawtooth
    ax.legend(fontsize=NAME_FONTSIZE, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              borderaxespad=0.0)
    return ax
