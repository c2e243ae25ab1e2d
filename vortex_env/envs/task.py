"""The coverage task: the reference point moving along the trajectory, errors and coverage.

Pure numpy on the planner's output (no pymunk, no gymnasium). All per-step work is O(1) in the
path's length: the current reference index says which segment and which scan line to look at.
The per-step code (the task's methods, the observation, the reward, the ``info`` dict) reads
plain-Python copies of the arrays, :attr:`CoverageTask.view` (a :class:`TaskView`): indexing a
numpy array for one scalar costs ~0.1-0.2 us, a list ~0.02 us; the values are the same doubles.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from vortex_env.config import TaskConfig

if TYPE_CHECKING:  # type hints only: no runtime import of the planners
    from vortex_env.paths import CoveragePath, Trajectory

#: relative tolerance of "a straight continuation of the scan line": direction (1 - cos) and
#: lateral offset (as a fraction of zeta) [-]
COLLINEAR_TOL = 1e-6
#: segment-kind codes of trajectory points
SCAN, TRANSIT, PAUSE = 0, 1, 2
KIND_NAMES = ("scan", "transit", "pause")


class TaskView(NamedTuple):
    """The task's arrays as plain-Python lists, for the per-step code (the same values).

    Indexed by trajectory point ``k`` (``px`` ... ``seg``) or by waypoint segment ``j``
    (``seg_a`` ... ``latest_scan``); read-only by convention: the task owns them.
    """

    px: list[float]  # trajectory points, x [m]
    py: list[float]  # trajectory points, y [m]
    kind: list[int]  # segment kind of each point: SCAN, TRANSIT or PAUSE
    scan: list[bool]  # whether each point is on a scan line
    v_ref: list[float]  # reference speed at each point (0 in a pause) [m/s]
    seg: list[int]  # the waypoint segment each point is on
    seg_a: list[tuple[float, float]]  # segment start points [m]
    seg_u: list[tuple[float, float]]  # segment unit directions (0, 0 for zero length) [-]
    seg_heading: list[float]  # segment directions of travel [rad]
    seg_len: list[float]  # segment lengths [m]
    latest_scan: list[int]  # the scan segment the sensor records on from segment j, or -1


class CoverageTask:
    """Follows a ``Trajectory`` of a ``CoveragePath``; ``mode`` is ``"time"`` or ``"progress"``.

    Args:
        path: the planned path (its waypoints give the reference segments).
        trajectory: the time-indexed trajectory along ``path``, one point per control step.
        cfg: the task parameters (coverage cell [m], reach radius [m], ...).
        mode: ``"time"`` (p_ref advances one point per step) or ``"progress"`` (it advances
            only while the robot is within ``cfg.reach_radius`` of it).
        zeta: sensor swath width = scan-line spacing [m].
    """

    def __init__(self, path: CoveragePath, trajectory: Trajectory, cfg: TaskConfig, mode: str,
                 zeta: float) -> None:
        self.path, self.trajectory, self.cfg, self.mode = path, trajectory, cfg, mode
        self.zeta = zeta  # sensor swath width = scan-line spacing [m]
        pts = np.asarray(trajectory.points, dtype=float)
        self.points = pts
        self.n = len(pts)
        self.scan = np.asarray(trajectory.scan, dtype=bool)
        labels = np.asarray(trajectory.labels)
        self.labels = labels
        kind = np.full(self.n, TRANSIT, dtype=np.int8)
        kind[self.scan] = SCAN
        kind[labels == "pause"] = PAUSE
        self.kind = kind
        self.v_ref = np.asarray(trajectory.v_ref, dtype=float).copy()
        self.v_ref[kind == PAUSE] = 0.0
        wps = np.asarray(path.waypoints, dtype=float)
        seg = np.clip(np.asarray(trajectory.segment_index, dtype=int), 0, max(len(wps) - 2, 0))
        self.seg = seg
        self.seg_a = wps[:-1]  # segment start points [m]
        d = wps[1:] - wps[:-1]
        self.seg_len = np.hypot(d[:, 0], d[:, 1])  # [m]
        with np.errstate(invalid="ignore", divide="ignore"):
            self.seg_u = np.where(self.seg_len[:, None] > 0, d / self.seg_len[:, None], 0.0)
        # scan segments: the waypoint segments whose points are on a scan line
        scan_segs = np.unique(seg[self.scan])
        self.scan_segs = scan_segs
        n_cells = np.maximum(1, np.ceil(self.seg_len[scan_segs] / cfg.coverage_cell)).astype(int)
        self._cell_offset = dict(zip(scan_segs.tolist(),
                                     np.concatenate([[0], np.cumsum(n_cells)[:-1]]).tolist()))
        self._n_cells = dict(zip(scan_segs.tolist(), n_cells.tolist()))
        self.covered = np.zeros(int(n_cells.sum()) if len(n_cells) else 1, dtype=bool)
        self._total_cells = max(1, int(n_cells.sum()))
        # the scan segment the sensor records on while p_ref is on segment j: j itself, or the
        # scan that j continues in a straight line (the overrun and run-out: a robot lagging
        # p_ref there is still on the scan line); -1 elsewhere: the sensor records on the scan
        # line only, and a sawtooth's return passes within zeta/2 of the line it leaves
        latest = np.full(len(wps), -1, dtype=int)
        is_scan = np.zeros(len(wps), dtype=bool)
        is_scan[scan_segs] = True
        cur = -1
        for j in range(len(wps) - 1):
            if is_scan[j]:
                cur = j
            elif cur >= 0:
                u, a = self.seg_u[cur], self.seg_a[cur]
                off = wps[j] - a
                straight = (float(u @ self.seg_u[j]) > 1.0 - COLLINEAR_TOL
                            and abs(u[0] * off[1] - u[1] * off[0]) < COLLINEAR_TOL * zeta)
                cur = cur if straight else -1
            latest[j] = cur
        self._latest_scan = latest
        # plain-Python mirrors of the arrays for the per-step code (same values)
        xy = pts.reshape(-1, 2)
        seg_u = [tuple(r) for r in self.seg_u.tolist()]
        #: the per-step view of the arrays above (lists; see the module docstring)
        self.view = TaskView(
            px=xy[:, 0].tolist(), py=xy[:, 1].tolist(), kind=kind.tolist(),
            scan=self.scan.tolist(), v_ref=self.v_ref.tolist(), seg=seg.tolist(),
            seg_a=[tuple(r) for r in self.seg_a.tolist()], seg_u=seg_u,
            seg_heading=[math.atan2(uy, ux) for ux, uy in seg_u],  # [rad]
            seg_len=self.seg_len.tolist(), latest_scan=latest.tolist())
        self.reset()

    # ------------------------------------------------------------------ lifecycle
    @property
    def duration(self) -> float:
        """Trajectory duration [s]: number of points times the control period."""
        return self.n * float(self.trajectory.ts)

    def reset(self, start_index: int = 0) -> None:
        """p_ref to point ``start_index`` (0: the first); covered: the cells that p_ref's path
        before it sweeps (none from the first point), as if the robot had followed it exactly."""
        self.idx = int(start_index)
        self.covered[:] = False
        if start_index > 0:
            cells = self.point_cells()[:start_index]
            self.covered[cells[cells >= 0]] = True
        self.n_covered = int(self.covered.sum())

    def point_cells(self) -> np.ndarray:
        """The coverage cell each trajectory point credits to a robot standing on it, as
        :meth:`update_coverage` would with p_ref there; -1 where none (computed once)."""
        if getattr(self, "_point_cells", None) is None:
            cells = np.full(self.n, -1, dtype=int)
            j = self._latest_scan[self.seg]
            for s in np.unique(j[j >= 0]):
                at = np.flatnonzero(j == s)
                d = self.points[at] - self.seg_a[s]
                u = self.seg_u[s]
                along = d @ u
                lateral = u[0] * d[:, 1] - u[1] * d[:, 0]
                ok = (np.abs(lateral) <= 0.5 * self.zeta) & (along >= 0.0) & (
                    along <= self.seg_len[s])
                k = np.minimum((along / self.cfg.coverage_cell).astype(int),
                               self._n_cells[s] - 1)
                cells[at[ok]] = self._cell_offset[s] + k[ok]
            self._point_cells = cells
        return self._point_cells

    @property
    def done(self) -> bool:
        """p_ref has reached the trajectory's last point."""
        return self.idx >= self.n - 1

    # ------------------------------------------------------------------ per step
    def advance(self, position: tuple[float, float]) -> int:
        """Move p_ref for one control step; return how many points it advanced."""
        old = self.idx
        last = self.n - 1
        if self.mode == "time":
            self.idx = old + 1 if old < last else last  # = min(idx + 1, last) for int idx
        else:
            # a pause keeps its duration; elsewhere advance while the robot is close to p_ref
            kind, reach = self.view.kind, self.cfg.reach_radius
            if kind[self.idx] == PAUSE and self.idx < last:
                if self._distance(position, self.idx) < reach:
                    self.idx += 1
            else:
                for _ in range(self.cfg.max_advance):
                    if self.idx >= last or kind[self.idx + 1] == PAUSE:
                        if self.idx < last and self._distance(position, self.idx) < reach:
                            self.idx += 1
                        break
                    if self._distance(position, self.idx) >= reach:
                        break
                    self.idx += 1
        return self.idx - old

    def _distance(self, position: tuple[float, float], i: int) -> float:
        v = self.view
        return math.hypot(position[0] - v.px[i], position[1] - v.py[i])

    def reference(self, offset: int = 0) -> tuple[float, float]:
        """The reference point ``offset`` points ahead of p_ref (clamped to the end) [m]."""
        k = min(self.idx + offset, self.n - 1)
        return (self.view.px[k], self.view.py[k])

    def tracking_error(self, position: tuple[float, float]) -> float:
        """Distance from the robot centre to p_ref [m]."""
        return self._distance(position, self.idx)

    def cross_track(self, position: tuple[float, float]) -> float:
        """Signed distance to the reference path near p_ref (left of travel positive) [m].

        The distance to the polyline of the current reference segment and its two neighbours, so
        that a robot lagging behind p_ref across a waypoint, still on the collinear segment
        before, is not counted as off the path. The sign is that of the nearest segment's side.
        """
        v = self.view
        j = v.seg[self.idx]
        seg_u, seg_a, seg_len = v.seg_u, v.seg_a, v.seg_len
        px, py = position
        best, best_signed = math.inf, 0.0
        for k in (j - 1, j, j + 1):
            if k < 0 or k >= len(seg_len):
                continue
            # _segment_distance(position, k), inlined
            ux, uy = seg_u[k]
            ax, ay = seg_a[k]
            dx, dy = px - ax, py - ay
            if ux == 0.0 and uy == 0.0:
                signed = math.hypot(dx, dy)
            else:
                s = dx * ux + dy * uy
                cross = ux * dy - uy * dx
                length = seg_len[k]
                if 0.0 <= s <= length:
                    signed = cross
                else:
                    ex, ey = (dx, dy) if s < 0.0 else (dx - ux * length, dy - uy * length)
                    signed = math.copysign(math.hypot(ex, ey), cross if cross != 0.0 else 1.0)
            if abs(signed) < best:
                best, best_signed = abs(signed), signed
        return best_signed if best < math.inf else self.tracking_error(position)

    def _segment_distance(self, position: tuple[float, float], k: int) -> float:
        """Signed distance from ``position`` to segment ``k`` (clamped at its ends) [m]."""
        v = self.view
        ux, uy = v.seg_u[k]
        ax, ay = v.seg_a[k]
        dx, dy = position[0] - ax, position[1] - ay
        if ux == 0.0 and uy == 0.0:
            return math.hypot(dx, dy)
        s = dx * ux + dy * uy
        cross = ux * dy - uy * dx
        length = v.seg_len[k]
        if 0.0 <= s <= length:
            return cross
        ex, ey = (dx, dy) if s < 0.0 else (dx - ux * length, dy - uy * length)
        return math.copysign(math.hypot(ex, ey), cross if cross != 0.0 else 1.0)

    def line_offset(self, position: tuple[float, float]) -> float:
        """Signed perpendicular distance to the current segment's line (left positive) [m]."""
        v = self.view
        j = v.seg[self.idx]
        ux, uy = v.seg_u[j]
        ax, ay = v.seg_a[j]
        return ux * (position[1] - ay) - uy * (position[0] - ax)

    def segment_heading(self) -> float:
        """Direction of travel of the current reference segment [rad]."""
        v = self.view
        ux, uy = v.seg_u[v.seg[self.idx]]
        return math.atan2(uy, ux)

    def update_coverage(self, position: tuple[float, float]) -> float:
        """Mark the scan-line cells the sensor swath covers now; return the coverage gained.

        A cell of ``coverage_cell`` along a scan line counts as covered when the robot centre
        passes within zeta/2 of the line there while p_ref is on that line or its straight
        continuation. This is the swept-area fraction of SPEC §8 along the line, not across
        it: a robot offset by d leaves a strip d wide of the line's zeta-wide band unswept,
        which is counted as covered (the errors that matter are millimetres against zeta of
        5-30 cm)."""
        v = self.view
        j = v.latest_scan[v.seg[self.idx]]
        if j < 0:
            return 0.0
        ux, uy = v.seg_u[j]
        ax, ay = v.seg_a[j]
        dx, dy = position[0] - ax, position[1] - ay
        s = dx * ux + dy * uy
        if abs(ux * dy - uy * dx) > 0.5 * self.zeta or s < 0.0 or s > v.seg_len[j]:
            return 0.0
        k = self._cell_offset[j] + min(int(s / self.cfg.coverage_cell), self._n_cells[j] - 1)
        if self.covered[k]:
            return 0.0
        self.covered[k] = True
        self.n_covered += 1
        return 1.0 / self._total_cells

    def scan_cells(self, j: int) -> tuple[int, int]:
        """``(offset, count)``: where scan segment ``j``'s cells start in ``covered``, and how
        many it has (a ``KeyError`` for a segment that is not a scan)."""
        return self._cell_offset[j], self._n_cells[j]

    @property
    def coverage(self) -> float:
        """Fraction of the scan lines' cells swept so far [0-1]."""
        return self.n_covered / self._total_cells
