"""The observation vector: what a tracking controller on the robot knows, in its body frame.

Everything comes from the robot's sensors (noisy, late motion-capture position and yaw, gyro,
IMU, load cells, the tether's load cell) and the planned trajectory; nothing that only the
simulator knows (with ``fidelity="ideal"`` the tether entries are the true pull).

====  ==========================================  =======  ===================
idx   meaning                                     unit     range
====  ==========================================  =======  ===================
0-1   p_ref relative to the robot, body x, y      m        [-R, R] (clipped)
2-7   3 look-ahead reference points, body x, y    m        [-R, R] (clipped)
8     heading error e_delta = atan2(y0, x0)       rad      [-pi, pi]
9     reference segment heading - robot yaw       rad      [-pi, pi]
10    offset from the current segment's line (left +) m     [-R, R]
11    forward speed from differenced position     m/s      [-1, 1]
12    yaw rate (gyro)                             rad/s    [-10, 10]
13    on a scan segment (1/0)                     -        [0, 1]
14    on a transit segment (1/0)                  -        [0, 1]
15    pausing (1/0)                               -        [0, 1]
16    v_ref of the current segment (0 in pause)   m/s      [0, 1]
17    measured adhesion F_VA (load cells + G2)    N        [-50, 150]
18    adhesion reference F_ref                    N        [0, 150]
19    throttle applied last step                  -        [0, 1]
20    cos(alpha) from the IMU                     -        [-1, 1]
21-22 down-slope unit vector * sin(alpha), body   -        [-1, 1]
23-24 tether pull, its load cell's reading, body   N        [-100, 100]
25    trajectory progress idx / (K - 1)           -        [0, 1]
26-27 current segment's direction, body x, y      -        [-1, 1]
      (= cos, sin of entry 9: continuous where 9 wraps at +-pi, i.e. driving backwards)
====  ==========================================  =======  ===================

R is ``TaskConfig.obs_position_range`` (1 m by default). Look-ahead offsets are
``TaskConfig.lookahead_steps`` (25, 50, 100 control steps: 0.5, 1, 2 s ahead).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from vortex_env.envs.task import PAUSE, SCAN, TRANSIT, CoverageTask

if TYPE_CHECKING:  # type hints only: no runtime import of the sensor model
    from vortex_env.physics.sensors import Reading

#: index of each named entry
P_REF = slice(0, 2)
LOOKAHEAD = slice(2, 8)
HEADING_ERROR = 8
SEGMENT_HEADING = 9
CROSS_TRACK = 10
SPEED = 11
YAW_RATE = 12
IS_SCAN, IS_TRANSIT, IS_PAUSE = 13, 14, 15
V_REF = 16
FORCE = 17
FORCE_REF = 18
THROTTLE = 19
COS_ALPHA = 20
DOWNSLOPE = slice(21, 23)
TETHER = slice(23, 25)
PROGRESS = 25
SEGMENT_DIR = slice(26, 28)
SIZE = 28

#: the observation of the robot's mirror image in its body x axis (left and right swapped): each
#: entry times its sign here. Lateral coordinates (body y), signed angles, the yaw rate and the
#: signed offset change sign; distances ahead, speeds, forces and flags do not. On a floor or a
#: ceiling the mirrored robot on the mirrored path is as physical as the original (the robot is
#: left-right symmetric; on a wall its gravity is mirrored with it): a policy may be asked to
#: answer a mirrored observation with the mirrored action (``train.symmetry``).
MIRROR_SIGNS = tuple(-1.0 if i in (1, 3, 5, 7, HEADING_ERROR, SEGMENT_HEADING, CROSS_TRACK,
                                   YAW_RATE, DOWNSLOPE.stop - 1, TETHER.stop - 1,
                                   SEGMENT_DIR.stop - 1) else 1.0 for i in range(SIZE))

N_LOOKAHEAD = 3


#: the ranges of the observation's physical entries (the table above; values beyond are clipped)
SPEED_RANGE = 1.0  # forward speed [m/s]: |v| <= this (5.5x the wheels' 0.18 m/s)
YAW_RATE_RANGE = 10.0  # gyro yaw rate [rad/s]
FORCE_RANGE = (-50.0, 150.0)  # measured F_VA [N] (the load cells' noise can read below 0)
FORCE_REF_MAX = 150.0  # F_ref [N] (2x the EDF's 70 N)
TETHER_RANGE = 100.0  # tether pull per body axis [N] (a taut cable can pull more: clipped)


def bounds(position_range: float) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the observation ``Box`` (float32); ``position_range`` [m]."""
    r, v, w, t = position_range, SPEED_RANGE, YAW_RATE_RANGE, TETHER_RANGE
    f_lo, f_hi = FORCE_RANGE
    lo = np.array([-r] * 8 + [-math.pi, -math.pi, -r, -v, -w, 0, 0, 0, 0.0, f_lo, 0.0, 0.0,
                   -1.0, -1.0, -1.0, -t, -t, 0.0, -1.0, -1.0], dtype=np.float32)
    hi = np.array([r] * 8 + [math.pi, math.pi, r, v, w, 1, 1, 1, 1.0, f_hi, FORCE_REF_MAX, 1.0,
                   1.0, 1.0, 1.0, t, t, 1.0, 1.0, 1.0], dtype=np.float32)
    if lo.size != SIZE or hi.size != SIZE:  # an invariant of this module, kept under python -O
        raise RuntimeError(f"observation bounds have {lo.size} and {hi.size} entries, "
                           f"not SIZE = {SIZE}")
    return lo, hi


def wrap(angle: float) -> float:
    """Angle wrapped to [-pi, pi) [rad]."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def to_body(dx: float, dy: float, c: float, s: float) -> tuple[float, float]:
    """World-frame vector to the body frame of a robot with heading (cos, sin) = (c, s)."""
    return (c * dx + s * dy, -s * dx + c * dy)


_TWO_PI = 2.0 * math.pi


def _clip_ufunc() -> np.ufunc | None:
    """numpy's ``clip`` ufunc, which ``np.clip`` reaches after its Python-level dispatch (not a
    public name: ``numpy._core.umath`` in numpy 2, ``numpy.core.umath`` in 1.x), or None."""
    for name in ("_core", "core"):
        module = np.__dict__.get(name)  # no attribute access: numpy 2 warns on ``np.core``
        clip = getattr(getattr(module, "umath", None), "clip", None)
        if isinstance(clip, np.ufunc):
            return clip
    return None


_CLIP = _clip_ufunc()


def as_array(values: list[float], low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """``values`` as a new float32 array clipped to ``[low, high]`` (float32 bounds).

    = ``np.clip(float64 values, low, high).astype(float32)``: the bounds are float32 numbers and
    rounding is monotonic, so clipping after the cast gives the same values (NaN kept); one ufunc
    call instead of ``np.clip``'s Python layers or a maximum and a minimum.
    """
    out = np.array(values, dtype=np.float32)
    if _CLIP is not None:
        _CLIP(out, low, high, out=out)
    else:
        np.maximum(out, low, out=out)
        np.minimum(out, high, out=out)
    return out
_SCAN_FLAGS = {SCAN: (1.0, 0.0, 0.0), TRANSIT: (0.0, 1.0, 0.0), PAUSE: (0.0, 0.0, 1.0)}


def observation_list(r: Reading, task: CoverageTask, lookahead: tuple[int, ...], speed: float,
                     f_ref: float, throttle: float, tether_pull: tuple[float, float]
                     ) -> list[float]:
    """The observation as a list of floats in the order of the table above, not yet clipped.

    From the sensor reading ``r`` (a :class:`~vortex_env.physics.sensors.Reading`), the
    ``CoverageTask`` ``task`` at its current p_ref, the look-ahead offsets [control steps], the
    speed from differenced positions [m/s], F_ref [N], the throttle [0-1] and the tether's pull
    in the surface frame [N]; the task's arrays are read through ``task.view``.
    ``task.reference(k)``, ``.segment_heading()``, ``.line_offset()``,
    :func:`to_body` and :func:`wrap` are inlined (the same operations).
    """
    x, y, yaw = r.x, r.y, r.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    v = task.view
    px_, py_, idx, last = v.px, v.py, task.idx, task.n - 1
    dx, dy = px_[idx] - x, py_[idx] - y
    bx, by = c * dx + s * dy, -s * dx + c * dy
    obs = [bx, by]
    for off in lookahead:
        k = idx + off
        if k > last:
            k = last
        dx, dy = px_[k] - x, py_[k] - y
        obs += (c * dx + s * dy, -s * dx + c * dy)
    if len(obs) < HEADING_ERROR:  # fewer than N_LOOKAHEAD look-ahead steps configured
        obs += [0.0] * (HEADING_ERROR - len(obs))
    j = v.seg[idx]
    ux, uy = v.seg_u[j]
    ax, ay = v.seg_a[j]
    ca = r.cos_phi * r.cos_theta  # = cos(phi) cos(theta)
    # down-slope is -y in the surface frame; in the body frame (-sin yaw, -cos yaw) * sin(alpha)
    sa = 1.0 - ca * ca
    sa = math.sqrt(sa if sa > 0.0 else 0.0)  # = sqrt(max(0, 1 - ca^2))
    tx, ty = tether_pull
    obs += (
        math.atan2(by, bx) if (bx or by) else 0.0,  # HEADING_ERROR
        (v.seg_heading[j] - yaw + math.pi) % _TWO_PI - math.pi,  # SEGMENT_HEADING
        ux * (y - ay) - uy * (x - ax),  # CROSS_TRACK (offset from the segment's line)
        speed,  # SPEED
        r.yaw_rate,  # YAW_RATE
    )
    obs += _SCAN_FLAGS[v.kind[idx]]  # IS_SCAN, IS_TRANSIT, IS_PAUSE
    obs += (
        v.v_ref[idx],  # V_REF
        r.f_va, f_ref, throttle,  # FORCE, FORCE_REF, THROTTLE
        ca,  # COS_ALPHA
        -s * sa, -c * sa,  # DOWNSLOPE
        c * tx + s * ty, -s * tx + c * ty,  # TETHER
        idx / (last if last > 1 else 1),  # PROGRESS
        c * ux + s * uy, -s * ux + c * uy,  # SEGMENT_DIR (continuous form of SEGMENT_HEADING)
    )
    return obs
