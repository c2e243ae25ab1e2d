"""The observation vector: what a tracking controller on the robot knows, in its body frame.

Everything comes from the robot's sensors (noisy motion-capture position and yaw, gyro, IMU,
load cells) and the planned trajectory; nothing that only the simulator knows.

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
23-24 tether pull on the robot, body x, y         N        [-100, 100]
25    trajectory progress idx / (K - 1)           -        [0, 1]
26-27 current segment's direction, body x, y      -        [-1, 1]
      (= cos, sin of entry 9: continuous where 9 wraps at +-pi, i.e. driving backwards)
====  ==========================================  =======  ===================

R is ``TaskConfig.obs_position_range`` (1 m by default). Look-ahead offsets are
``TaskConfig.lookahead_steps`` (25, 50, 100 control steps: 0.5, 1, 2 s ahead).
"""

from __future__ import annotations

import math

import numpy as np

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

N_LOOKAHEAD = 3


def bounds(position_range: float) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the observation ``Box`` (float32)."""
    r = position_range
    lo = np.array([-r] * 8 + [-math.pi, -math.pi, -r, -1.0, -10.0, 0, 0, 0, 0.0, -50.0, 0.0, 0.0,
                   -1.0, -1.0, -1.0, -100.0, -100.0, 0.0, -1.0, -1.0], dtype=np.float32)
    hi = np.array([r] * 8 + [math.pi, math.pi, r, 1.0, 10.0, 1, 1, 1, 1.0, 150.0, 150.0, 1.0,
                   1.0, 1.0, 1.0, 100.0, 100.0, 1.0, 1.0, 1.0], dtype=np.float32)
    assert lo.size == SIZE and hi.size == SIZE
    return lo, hi


def wrap(angle: float) -> float:
    """Angle wrapped to [-pi, pi) [rad]."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def to_body(dx: float, dy: float, c: float, s: float) -> tuple[float, float]:
    """World-frame vector to the body frame of a robot with heading (cos, sin) = (c, s)."""
    return (c * dx + s * dy, -s * dx + c * dy)
