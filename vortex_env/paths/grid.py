"""Occupancy grids: metres <-> cells, and the cells a straight segment passes through.

Cell ``(cx, cy)`` covers ``[x0 + cx·h, x0 + (cx + 1)·h) × [y0 + cy·h, y0 + (cy + 1)·h)`` where
``(x0, y0)`` is the grid origin (lower-left corner of cell ``(0, 0)``) and ``h`` the resolution.
Occupancy arrays are indexed ``[row, col] = [cy, cx]``; cells are written ``(x, y) = (cx, cy)``.
"Cell coordinates" are continuous: cell centres at integers, cell ``c`` spans ``[c − ½, c + ½]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: half a cell, the offset between a cell's corner and its centre [cells]
HALF_CELL = 0.5


def metres_to_cells(points: np.ndarray, origin: Sequence[float], resolution: float) -> np.ndarray:
    """The ``(M, 2)`` int ``(x, y)`` cells containing ``points`` ``(M, 2)`` [m]."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.floor((p - np.asarray(origin, dtype=float)) / resolution).astype(np.int64)


def metres_to_coords(points: np.ndarray, origin: Sequence[float], resolution: float) -> np.ndarray:
    """Continuous cell coordinates ``(M, 2)`` (cell centres at integers) of ``points`` [m]."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return (p - np.asarray(origin, dtype=float)) / resolution - HALF_CELL


def cells_to_metres(cells: np.ndarray, origin: Sequence[float], resolution: float) -> np.ndarray:
    """Surface points ``(M, 2)`` [m] of cell coordinates ``cells`` (int cells map to centres)."""
    c = np.asarray(cells, dtype=float).reshape(-1, 2)
    return np.asarray(origin, dtype=float) + (c + HALF_CELL) * resolution


@dataclass(frozen=True)
class Grid:
    """A regular grid on the surface.

    ``origin`` is the lower-left corner of cell ``(0, 0)`` [m], ``resolution`` the cell size [m],
    ``shape`` the occupancy array shape ``(rows, cols) = (ny, nx)``.
    """

    origin: tuple[float, float]
    resolution: float
    shape: tuple[int, int]

    @classmethod
    def covering(cls, lo: Sequence[float], hi: Sequence[float], resolution: float) -> Grid:
        """The grid whose cells cover the box ``[lo, hi]`` [m] with origin at ``lo``."""
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"grid_resolution={resolution!r} is out of range; allowed (0, inf)")
        lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        nx, ny = (np.floor((hi_a - lo_a) / resolution).astype(int) + 1).tolist()
        return cls((float(lo_a[0]), float(lo_a[1])), float(resolution), (int(ny), int(nx)))

    def to_cells(self, points: np.ndarray) -> np.ndarray:
        """The int ``(x, y)`` cells containing ``points`` [m]."""
        return metres_to_cells(points, self.origin, self.resolution)

    def to_coords(self, points: np.ndarray) -> np.ndarray:
        """Continuous cell coordinates of ``points`` [m]."""
        return metres_to_coords(points, self.origin, self.resolution)

    def to_metres(self, cells: np.ndarray) -> np.ndarray:
        """Surface points [m] of cell coordinates (cell centres for int cells)."""
        return cells_to_metres(cells, self.origin, self.resolution)


def line_cells(start: Sequence[int], goal: Sequence[int]) -> np.ndarray:
    """The cells ``(M, 2)`` the segment between the centres of two int cells passes through.

    Supercover walk: one axis step per crossed cell border, a diagonal step where the segment
    passes exactly through a cell corner. Computed exactly in integers (no rounding).
    """
    x0, y0 = (int(v) for v in start)
    x1, y1 = (int(v) for v in goal)
    nx, ny = abs(x1 - x0), abs(y1 - y0)
    sx, sy = (1 if x1 >= x0 else -1), (1 if y1 >= y0 else -1)
    if nx == 0 or ny == 0:
        n = max(nx, ny)
        k = np.arange(n + 1)
        return np.column_stack([x0 + sx * k * (nx > 0), y0 + sy * k * (ny > 0)]).astype(np.int64)
    # border crossings at t = (2k + 1) / (2 nx) and (2j + 1) / (2 ny), scaled by 2·nx·ny
    keys = np.concatenate([(2 * np.arange(nx) + 1) * ny, (2 * np.arange(ny) + 1) * nx])
    is_x = np.concatenate([np.ones(nx, dtype=bool), np.zeros(ny, dtype=bool)])
    unique, inverse = np.unique(keys, return_inverse=True)
    step_x = np.bincount(inverse, weights=is_x, minlength=unique.size) > 0
    step_y = np.bincount(inverse, weights=~is_x, minlength=unique.size) > 0
    xs = x0 + sx * np.concatenate([[0], np.cumsum(step_x)])
    ys = y0 + sy * np.concatenate([[0], np.cumsum(step_y)])
    return np.column_stack([xs, ys]).astype(np.int64)


def segment_cells(p: Sequence[float], q: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The cells a segment between two points in cell coordinates passes through, in order.

    Returns ``(cells, t_mid)``: the ``(M, 2)`` int cells and, for each, the segment parameter
    ``t ∈ [0, 1]`` at the middle of its stretch inside that cell. Cells touched only at a
    corner are left out (the segment meets them in a single point).
    """
    pa, qa = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    d = qa - pa
    ts = [np.array([0.0, 1.0])]
    for axis in range(2):
        if d[axis] != 0.0:
            lo, hi = sorted((pa[axis], qa[axis]))
            borders = np.arange(math.ceil(lo - HALF_CELL), math.floor(hi - HALF_CELL) + 1)
            ts.append((borders + HALF_CELL - pa[axis]) / d[axis])
    t = np.unique(np.clip(np.concatenate(ts), 0.0, 1.0))
    if t.size < 2:  # p == q
        return np.floor(pa + HALF_CELL).astype(np.int64)[None, :], np.zeros(1)
    t0, t1 = t[:-1], t[1:]
    mid = 0.5 * (t0 + t1)
    cells = np.floor(pa + mid[:, None] * d + HALF_CELL).astype(np.int64)
    new = np.concatenate([[True], np.any(np.diff(cells, axis=0) != 0, axis=1)])
    first = np.flatnonzero(new)
    last = np.concatenate([first[1:] - 1, [cells.shape[0] - 1]])
    return cells[first], 0.5 * (t0[first] + t1[last])


def segment_free(occupancy: np.ndarray, p: Sequence[float], q: Sequence[float]) -> bool:
    """Whether the segment ``p → q`` (cell coordinates) crosses only free in-grid cells."""
    cells, _ = segment_cells(p, q)
    ny, nx = occupancy.shape
    x, y = cells[:, 0], cells[:, 1]
    if x.min() < 0 or y.min() < 0 or x.max() >= nx or y.max() >= ny:
        return False
    return not bool(occupancy[y, x].any())
