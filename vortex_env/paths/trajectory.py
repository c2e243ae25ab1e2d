"""Time-indexed reference trajectories from waypoints (paper Section III).

Consecutive points lie ``l = ts · v`` apart along each waypoint segment (``v = v_scan`` on scan
stretches, ``v_transit`` elsewhere); the last point of each segment is its end waypoint, so the
last step into a waypoint is at most ``l``. The first point is the first waypoint. At each pause
waypoint the point is repeated ``pause / ts`` more times, labelled ``"pause"``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vortex_env.config import check_range

#: relative tolerance of "pause is a multiple of ts" and of "a segment holds a whole number of
#: steps" (then no extra tiny step is added) [-]
MULTIPLE_RTOL = 1e-9

LABEL_SCAN = "scan"
LABEL_TRANSIT = "transit"
LABEL_PAUSE = "pause"
#: the kind of a pause point
KIND_PAUSE = "pause"


#: most points a trajectory may have (10 M: 2.3 days of reference at the 20 ms control step) [-]
MAX_POINTS = 10_000_000

@dataclass(frozen=True, eq=False)
class Trajectory:
    """A reference trajectory, one point per control period ``ts``.

    - ``points``: ``(K, 2)`` reference positions [m];
    - ``labels``: ``(K,)`` str, ``"scan"``, ``"transit"`` or ``"pause"``;
    - ``scan``: ``(K,)`` bool, True exactly on the points of scan stretches (a scan segment's
      points after its start waypoint, up to and including its end waypoint);
    - ``v_ref``: ``(K,)`` reference speed of the point's segment [m/s], 0 on pause points;
    - ``segment_index``: ``(K,)`` int, the waypoint segment (``i``: waypoint ``i`` → ``i + 1``)
      the point lies on; a pause point belongs to the segment it ends (the first point to 0);
    - ``kinds``: ``(K,)`` str, the segment kind (``"scan"``, ``"approach"``, ...) or ``"pause"``;
    - ``ts``: the period [s].
    """

    points: np.ndarray
    labels: np.ndarray
    scan: np.ndarray
    v_ref: np.ndarray
    segment_index: np.ndarray
    kinds: np.ndarray
    ts: float

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @property
    def duration(self) -> float:
        """Total duration ``K · ts`` [s]."""
        return len(self) * self.ts

    @property
    def is_pause(self) -> np.ndarray:
        """``(K,)`` bool, True on pause points."""
        return self.labels == LABEL_PAUSE


def pause_repeats(pause: float, ts: float) -> int:
    """``pause / ts`` as an int; ValueError if ``pause`` [s] is not a multiple of ``ts`` [s]."""
    ratio = pause / ts
    n = round(ratio)
    if abs(ratio - n) > MULTIPLE_RTOL * max(1.0, abs(ratio)):
        raise ValueError(
            f"pause={pause!r} s must be a whole multiple of ts={ts!r} s (pause/ts = {ratio:.6g})"
        )
    return int(n)


def build_trajectory(
    waypoints: np.ndarray,
    *,
    kinds: Sequence[str],
    scan: np.ndarray,
    pause_points: np.ndarray,
    ts: float,
    v_scan: float,
    v_transit: float | None = None,
    pause: float = 0.0,
) -> Trajectory:
    """Interpolate ``waypoints`` ``(N, 2)`` [m] into a :class:`Trajectory` (vectorised).

    ``kinds`` and ``scan`` give each of the ``N − 1`` segments its kind and whether it is a
    scan stretch (speed ``v_scan`` [m/s]; ``v_transit`` [m/s], default ``v_scan``, elsewhere).
    ``pause_points`` ``(N,)`` bool marks the waypoints held for ``pause`` [s], a multiple of
    ``ts`` [s].
    """
    ts = check_range("ts", ts, 0.0, lo_open=True, hi_open=True)
    v_scan = check_range("v_scan", v_scan, 0.0, lo_open=True, hi_open=True)
    v_transit = v_scan if v_transit is None else v_transit
    v_transit = check_range("v_transit", v_transit, 0.0, lo_open=True, hi_open=True)
    pause = check_range("pause", pause, 0.0, hi_open=True)
    repeats = pause_repeats(pause, ts)

    w = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    n_seg = w.shape[0] - 1
    seg_scan = np.asarray(scan, dtype=bool).reshape(-1)
    pauses = np.asarray(pause_points, dtype=bool).reshape(-1)
    if n_seg < 1 or len(kinds) != n_seg or seg_scan.size != n_seg or pauses.size != n_seg + 1:
        raise ValueError(
            f"need >= 2 waypoints with one kind and scan flag per segment and one pause flag "
            f"per waypoint; got {w.shape[0]} waypoints, {len(kinds)} kinds, {seg_scan.size} "
            f"scan flags, {pauses.size} pause flags"
        )
    start, delta = w[:-1], np.diff(w, axis=0)
    length = np.hypot(delta[:, 0], delta[:, 1])
    if not np.all(np.isfinite(length)) or np.any(length == 0.0):
        bad = int(np.flatnonzero(~(length > 0.0))[0])
        raise ValueError(f"waypoints {bad} and {bad + 1} coincide or are not finite")
    speed = np.where(seg_scan, v_scan, v_transit)
    step = ts * speed
    ratio = length / step
    whole = np.round(ratio)
    near = np.abs(ratio - whole) <= MULTIPLE_RTOL * np.maximum(1.0, ratio)
    # at least one step per segment (one shorter than a step is covered in one)
    steps_f = np.maximum(np.where(near, whole, np.ceil(ratio)), 1)
    total = float(np.sum(steps_f)) + repeats * float(pauses.sum())
    if not total <= MAX_POINTS:  # also catches inf / NaN from extreme speeds and steps
        raise ValueError(f"the trajectory would have {total:.3g} points (ts={ts!r} s, "
                         f"v_scan={v_scan!r}, v_transit={v_transit!r} m/s, pause={pause!r} s); "
                         f"allowed <= {MAX_POINTS:.0e}: a larger ts or speed, or a shorter pause")
    n_steps = steps_f.astype(np.int64)

    seg = np.repeat(np.arange(n_seg), n_steps)
    first = np.cumsum(n_steps) - n_steps
    k = np.arange(seg.size) - first[seg] + 1
    frac = k * step[seg] / length[seg]
    pts = start[seg] + frac[:, None] * delta[seg]
    last = np.cumsum(n_steps) - 1
    pts[last] = w[1:]  # each segment ends exactly on its waypoint

    pts = np.vstack([w[:1], pts])
    seg = np.concatenate([[0], seg])
    on_scan = np.concatenate([[False], seg_scan[seg[1:]]])
    v = np.concatenate([[speed[0]], speed[seg[1:]]])
    kind_names = np.array([*kinds, KIND_PAUSE])
    kind = kind_names[seg]

    # pause repeats: waypoint 0 is point 0, waypoint i + 1 is point last[i] + 1
    counts = np.ones(pts.shape[0], dtype=np.int64)
    if repeats:
        wp_point = np.concatenate([[0], last + 1])
        counts[wp_point[pauses]] += repeats
    block = np.cumsum(counts) - counts
    is_pause = np.ones(int(counts.sum()), dtype=bool)
    is_pause[block] = False
    pts = np.repeat(pts, counts, axis=0)
    seg = np.repeat(seg, counts)
    on_scan = np.repeat(on_scan, counts) & ~is_pause
    v = np.where(is_pause, 0.0, np.repeat(v, counts))
    kind = np.where(is_pause, KIND_PAUSE, np.repeat(kind, counts))
    labels = np.where(is_pause, LABEL_PAUSE, np.where(on_scan, LABEL_SCAN, LABEL_TRANSIT))
    for a in (pts, labels, on_scan, v, seg, kind):
        a.setflags(write=False)
    return Trajectory(pts, labels, on_scan, v, seg, kind, ts)

