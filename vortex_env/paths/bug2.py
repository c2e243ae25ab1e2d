"""Bug2 on an 8-connected occupancy grid, and simplification of its cell path.

Bug2 (Lumelsky & Stepanov 1987; Corke, *Robotics, Vision and Control*): move along the m-line
(start → goal) until the next m-line cell is occupied (the hit point), then follow the obstacle's
boundary with the obstacle on the left (Moore-neighbour tracing, clockwise neighbour scan) until it
meets the m-line further along than the hit point (the leave point; where a diagonal follower step
would cross a diagonal m-line step at a cell corner, it steps onto the m-line cell there instead);
repeat, a blocked next cell making the leave point a new hit point. A boundary state (cell,
direction) seen twice means the follower came back without a leave point: the goal is unreachable.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .grid import line_cells, segment_free

#: the 8 neighbour offsets (dx, dy), counter-clockwise from east
NEIGHBOURS = ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))
_DIRECTION = {offset: i for i, offset in enumerate(NEIGHBOURS)}
#: boundary states per cell, the bound on the number of boundary-following steps [-]
_STATES_PER_CELL = len(NEIGHBOURS)

#: default simplification tolerance: largest deviation from the cell path [cells]
SIMPLIFY_TOLERANCE = 1.0


def _check_occupancy(occupancy: np.ndarray) -> np.ndarray:
    occ = np.asarray(occupancy)
    if occ.ndim != 2 or occ.dtype != bool:
        raise ValueError(
            f"occupancy must be a 2-D bool array, got {occ.dtype} of shape {occ.shape}"
        )
    return occ


def _check_cell(name: str, cell: Sequence[int], occ: np.ndarray) -> tuple[int, int]:
    c = np.asarray(cell)
    if c.shape != (2,) or not np.issubdtype(c.dtype, np.integer):
        raise ValueError(f"{name}={cell!r} must be an (x, y) pair of ints")
    x, y = int(c[0]), int(c[1])
    ny, nx = occ.shape
    if not (0 <= x < nx and 0 <= y < ny):
        raise ValueError(f"{name}={cell!r} is outside the grid; allowed x in [0, {nx}), "
                         f"y in [0, {ny})")
    if occ[y, x]:
        raise ValueError(f"{name}={cell!r} is inside an obstacle (occupied cell)")
    return x, y


def bug2(occupancy: np.ndarray, start: Sequence[int], goal: Sequence[int]) -> np.ndarray:
    """The Bug2 cell path ``(M, 2)`` int of ``(x, y)`` cells from ``start`` to ``goal``.

    ``occupancy`` is a 2-D bool array indexed ``[row, col] = [y, x]`` (True = occupied); cells
    outside it count as occupied. Each step goes to one of the 8 neighbours. ValueError if start
    or goal is occupied or outside, or the goal is unreachable.
    """
    occ = _check_occupancy(occupancy)
    s = _check_cell("start", start, occ)
    g = _check_cell("goal", goal, occ)
    cells, _ = bug2_cells(occ, s, g, line_cells(s, g))
    return cells


def bug2_cells(
    occ: np.ndarray, start: tuple[int, int], goal: tuple[int, int], mline: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Bug2 along a given m-line (connected cells from ``start`` to ``goal``).

    Returns the cell path ``(M, 2)`` and, per cell, whether it was reached moving along the
    m-line (True) or following a boundary (False). Start and goal must be free.
    """
    ny, nx = occ.shape
    pad = np.ones((ny + 2, nx + 2), dtype=bool)
    pad[1:-1, 1:-1] = occ

    def free(c: tuple[int, int]) -> bool:
        return not pad[c[1] + 1, c[0] + 1]

    line = [(int(x), int(y)) for x, y in mline]
    if line[0] != tuple(start) or line[-1] != tuple(goal):
        raise ValueError("the m-line must run from start to goal")
    index = {c: i for i, c in enumerate(line)}
    cur, k = line[0], 0
    path, on_line = [cur], [True]
    budget = _STATES_PER_CELL * pad.size
    steps = 0
    while cur != goal:
        nxt = line[k + 1]
        if free(nxt):
            cur, k = nxt, k + 1
            path.append(cur)
            on_line.append(True)
            continue
        hit_k = k
        d = _DIRECTION[(nxt[0] - cur[0], nxt[1] - cur[1])]
        seen: set[tuple[tuple[int, int], int]] = set()
        while True:
            steps += 1
            if steps > budget:
                raise ValueError("bug2 exceeded its step bound: the goal is unreachable")
            if (cur, d) in seen:
                raise ValueError(
                    f"goal {goal} is unreachable from {start}: the boundary follower returned "
                    f"to the hit point {line[hit_k]} without a leave point"
                )
            seen.add((cur, d))
            for i in range(1, len(NEIGHBOURS)):
                nd = (d - i) % len(NEIGHBOURS)
                c = (cur[0] + NEIGHBOURS[nd][0], cur[1] + NEIGHBOURS[nd][1])
                if free(c):
                    break
            else:
                raise ValueError(
                    f"goal {goal} is unreachable from {start}: cell {cur} is walled in"
                )
            back = NEIGHBOURS[(nd + 1) % len(NEIGHBOURS)]  # the last occupied neighbour scanned
            wall = (cur[0] + back[0], cur[1] + back[1])
            if nd % 2:  # diagonal: it crosses a diagonal m-line step through the same corner
                side = NEIGHBOURS[nd - 1]  # the axis neighbour beyond the corner, not scanned
                q = (cur[0] + side[0], cur[1] + side[1])
                if index.get(q, -1) > hit_k and free(q):
                    c = q  # step onto the m-line there instead of jumping over it
            d = _DIRECTION[(wall[0] - c[0], wall[1] - c[1])]
            cur = c
            path.append(cur)
            on_line.append(False)
            if cur == goal:
                break
            j = index.get(cur)
            if j is not None and j > hit_k:  # leave (a new hit point if blocked again)
                k = j
                on_line[-1] = True
                break
    if cur == goal:
        on_line[-1] = True
    return np.array(path, dtype=np.int64), np.array(on_line, dtype=bool)


def simplify_cells(
    points: np.ndarray,
    occupancy: np.ndarray,
    *,
    tolerance: float = SIMPLIFY_TOLERANCE,
    keep: np.ndarray | None = None,
) -> np.ndarray:
    """Indices of the few points of a cell path to keep (Ramer–Douglas–Peucker).

    ``points`` ``(M, 2)`` are cell coordinates (int cells or floats, centres at integers).
    A chord replaces the points between its ends when none deviates more than ``tolerance``
    [cells] from it, no ``keep`` point lies strictly inside, and it crosses only free cells
    of ``occupancy``. The first and last points are always kept; neighbouring points are
    always joined.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    m = pts.shape[0]
    if m <= 2:
        return np.arange(m)
    forced = np.zeros(m, dtype=bool) if keep is None else np.asarray(keep, dtype=bool)
    kept = {0, m - 1}
    stack = [(0, m - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        inner = pts[i + 1 : j]
        a, b = pts[i], pts[j]
        ab = b - a
        denom = float(ab @ ab)
        t = np.zeros(len(inner)) if denom == 0.0 else np.clip((inner - a) @ ab / denom, 0, 1)
        dev = np.hypot(*(inner - a - t[:, None] * ab).T)
        inner_forced = np.flatnonzero(forced[i + 1 : j])
        if inner_forced.size:
            split = i + 1 + int(inner_forced[0])
        elif dev.max() <= tolerance and segment_free(occupancy, a, b):
            continue
        elif dev.max() > 0.0:
            split = i + 1 + int(np.argmax(dev))
        else:
            split = (i + j) // 2
        kept.add(split)
        stack += [(i, split), (split, j)]
    return np.array(sorted(kept), dtype=np.int64)
