"""Reference-state initialisation: ``reset(options={"start": ...})`` starts an episode part-way
along the trajectory instead of at its first waypoint.

Options (each applies to that one reset; the next reset without them starts at the beginning):

- ``start``: ``"begin"`` (default: the path's first waypoint), ``"random"`` (a uniformly drawn
  trajectory point), ``"segment"`` (the first point of a uniformly drawn waypoint segment: each
  corner, return and line start equally likely, whatever its length) or ``"corner"`` (a point
  drawn uniformly in the ``CORNER_LEAD_S`` before a waypoint where the direction of travel turns
  by more than ``CORNER_TURN_DEG``: the pulse's 90 deg corners, the sawtooth's returns);
- ``start_index``: an int in [0, n - 2], that trajectory point (``n``:
  ``len(env.unwrapped.trajectory)``); excludes ``start``;
- ``start_position_jitter``: [0, 0.05] m, default 0.005: half-width of the uniform offset added
  to x and y of a drawn start;
- ``start_yaw_jitter``: [0, 0.5] rad, default 0.05: half-width of the uniform offset added to
  its heading;
- ``start_lag``: [0, 0.2] m, default 0: the robot starts behind p_ref, by a distance along the
  trajectory drawn uniformly in [0, ``start_lag``] (a robot that arrives late, as after a slide
  at a corner); p_ref's index is the drawn point's, the robot stands on the point that far
  before it, facing along that point's segment.

At a drawn point ``k`` p_ref's index is ``k``, the robot stands on the point (plus the jitter),
at rest, facing along the point's segment, or against it on a sawtooth ``return`` (driven
backwards, as the path wants), and the scan cells that p_ref's path before ``k`` sweeps count as
covered (so ``info["coverage"]`` is the fraction of the whole path, and a completed episode ends
at 1.0). Draws come from the env's ``np_random``: the same seed, the same start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from vortex_env.envs.task import CoverageTask

#: the ``start`` option's values
START_KINDS = ("begin", "random", "segment", "corner")
#: every reset option this module reads
START_OPTIONS = ("start", "start_index", "start_position_jitter", "start_yaw_jitter",
                 "start_lag")
#: default and largest jitter of a drawn start: position [m], heading [rad]
DEFAULT_POSITION_JITTER, MAX_POSITION_JITTER = 0.005, 0.05
DEFAULT_YAW_JITTER, MAX_YAW_JITTER = 0.05, 0.5
#: largest ``start_lag`` [m]: well inside the 0.30 m at which p_ref counts as lost
MAX_START_LAG = 0.2
#: a change of travel direction above this at a waypoint is a corner [deg]
CORNER_TURN_DEG = 45.0
#: ``start="corner"`` draws from this long a stretch before a corner [s]
CORNER_LEAD_S = 2.0
#: the segment kind driven backwards (the robot keeps facing along the scan lines)
BACKWARD_KINDS = ("return",)


@dataclass(frozen=True)
class StartSpec:
    """A parsed start request: ``kind`` in ``START_KINDS`` or ``"index"`` (with ``index``)."""

    kind: str
    index: int | None = None
    position_jitter: float = DEFAULT_POSITION_JITTER  # [m]
    yaw_jitter: float = DEFAULT_YAW_JITTER  # [rad]
    lag: float = 0.0  # the largest distance the robot starts behind p_ref [m]


def split_start_options(options: Mapping[str, Any] | None
                        ) -> tuple[StartSpec | None, dict[str, Any]]:
    """``(start, other options)``: the start options parsed and checked (a ``ValueError`` naming
    the key and the allowed values), None for a start at the beginning; the other options as
    they were."""
    options = dict(options or {})
    given = {k: options.pop(k) for k in START_OPTIONS if k in options}
    if not given:
        return None, options
    kind = given.get("start", "begin")
    if not isinstance(kind, str) or kind not in START_KINDS:
        raise ValueError(f"reset option start={kind!r}; allowed one of {list(START_KINDS)}")
    index = given.get("start_index")
    if index is not None:
        if isinstance(index, np.integer):
            index = int(index)
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise ValueError(f"reset option start_index={index!r} must be an int in [0, n - 2] "
                             "(n: the trajectory's points)")
        if "start" in given and kind != "begin":
            raise ValueError(f"reset options start={kind!r} and start_index={index} exclude "
                             "each other: give one")
        kind = "index"
    jitter = []
    for key, default, top, unit in (
            ("start_position_jitter", DEFAULT_POSITION_JITTER, MAX_POSITION_JITTER, "m"),
            ("start_yaw_jitter", DEFAULT_YAW_JITTER, MAX_YAW_JITTER, "rad"),
            ("start_lag", 0.0, MAX_START_LAG, "m")):
        v = given.get(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) \
                or not 0.0 <= float(v) <= top:
            raise ValueError(f"reset option {key}={v!r} is out of range; allowed "
                             f"[0, {top:g}] {unit}")
        jitter.append(float(v))
    if kind == "begin":
        return None, options  # the jitter keys alone: the normal start, nothing drawn
    return StartSpec(kind, index, *jitter), options


def check_start(spec: StartSpec | None, task: CoverageTask) -> None:
    """A ``start_index`` beyond the trajectory: a ``ValueError`` with the allowed range."""
    if spec is not None and spec.index is not None and spec.index > task.n - 2:
        raise ValueError(f"reset option start_index={spec.index} is out of range; allowed "
                         f"[0, {task.n - 2}] (this trajectory has {task.n} points)")


def facing(task: CoverageTask, k: int) -> float:
    """The heading [rad] a robot on trajectory point ``k`` has when it follows the path: along
    the point's segment, or against it on a segment driven backwards (``BACKWARD_KINDS``)."""
    j = task.view.seg[k]
    yaw = task.view.seg_heading[j]
    if task.path.kinds[j] in BACKWARD_KINDS:
        yaw = (yaw + 2.0 * math.pi) % (2.0 * math.pi) - math.pi  # yaw + pi, wrapped
    return yaw


def segment_starts(task: CoverageTask) -> np.ndarray:
    """The first trajectory point of each waypoint segment that has points (excluding the last
    point of the trajectory)."""
    seg = np.asarray(task.view.seg)
    starts = np.flatnonzero(np.diff(seg) != 0) + 1
    starts = np.concatenate([[0], starts])
    return starts[starts <= task.n - 2]


def corner_points(task: CoverageTask, lead_s: float = CORNER_LEAD_S) -> np.ndarray:
    """Trajectory points in the ``lead_s`` [s] before each waypoint where the direction of
    travel turns by more than ``CORNER_TURN_DEG`` (zero-length segments skipped)."""
    u = np.asarray(task.view.seg_u)
    seg = np.asarray(task.view.seg)
    lead = max(1, int(round(lead_s / float(task.trajectory.ts))))
    cos_max = math.cos(math.radians(CORNER_TURN_DEG))
    starts = segment_starts(task)
    out = []
    for a, b in zip(starts[:-1], starts[1:]):
        ua, ub = u[seg[a]], u[seg[b]]
        if not (ua.any() and ub.any()):
            continue
        if float(ua @ ub) < cos_max:  # a corner at point b
            out.append(np.arange(max(0, b - lead), b))
    if not out:
        return np.arange(0, task.n - 1)  # no corner (one straight line): anywhere
    pts = np.unique(np.concatenate(out))
    return pts[pts <= task.n - 2]


def point_behind(task: CoverageTask, k: int, distance: float) -> int:
    """The last trajectory point at least ``distance`` [m] before point ``k`` along the
    trajectory (its polyline through the points), or point 0 if the trajectory is shorter."""
    if distance <= 0.0:
        return k
    p = np.column_stack([task.view.px[:k + 1], task.view.py[:k + 1]])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
    before = np.flatnonzero(s[k] - s >= distance)
    return int(before[-1]) if len(before) else 0


def draw_start(task: CoverageTask, spec: StartSpec, rng: np.random.Generator
               ) -> tuple[int, tuple[float, float, float]]:
    """``(k, (x [m], y [m], yaw [rad]))``: the trajectory point ``spec`` asks for, drawn with
    ``rng``, and the robot's pose there (jittered; behind it with a ``lag``)."""
    check_start(spec, task)
    if spec.kind == "index":
        k = int(spec.index)
    elif spec.kind == "random":
        k = int(rng.integers(0, task.n - 1))
    else:
        pool = segment_starts(task) if spec.kind == "segment" else corner_points(task)
        k = int(pool[int(rng.integers(len(pool)))])
    # the robot's point: k, or behind it (no draw without a lag: the same starts as before)
    j = point_behind(task, k, float(rng.uniform(0.0, spec.lag))) if spec.lag > 0.0 else k
    x = task.view.px[j] + float(rng.uniform(-spec.position_jitter, spec.position_jitter))
    y = task.view.py[j] + float(rng.uniform(-spec.position_jitter, spec.position_jitter))
    yaw = facing(task, j) + float(rng.uniform(-spec.yaw_jitter, spec.yaw_jitter))
    return k, (x, y, yaw)
