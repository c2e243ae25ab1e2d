"""The pulse (square-wave) coverage path (paper Section III-B, Fig. 3).

Forward only. Odd lines (area frame ``y = (i − ½)·zeta``) run in +x through
``A_j' → A_j → B_j → B_j'`` at ``x = −P_offset, 0, S_L, S_L + P_offset``; even lines run in −x
through ``C_j' → C_j → D_j → D_j'`` at ``x = S_L + P_offset, S_L, 0, −P_offset`` (``j`` counts
line pairs). A 90° turn joins the lines. If the number of lines is odd, the last is an A/B line.
Segment kinds: ``align`` (A'→A, C'→C), ``scan`` (A→B, C→D), ``overrun`` (B→B', D→D'), ``shift``
(to the next line). By default it does not pause; a ``pause`` given to ``trajectory`` is held
at the primed waypoints.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .coverage import (
    GRID_RESOLUTION,
    CoveragePath,
    build_path,
    check_area,
    check_offset,
    check_origin,
    resolve_robot,
)

#: default pause at the primed waypoints [s]: none (the paper's pulse path does not stop)
PULSE_PAUSE = 0.0

#: kinds of the three segments along one line, then of the shift to the next line
LINE_KINDS = ("align", "scan", "overrun")
SHIFT_KIND = "shift"
#: waypoint name patterns of the +x (odd) and −x (even) lines and where pauses may be held
FORWARD_NAMES = ("A{j}'", "A{j}", "B{j}", "B{j}'")
BACKWARD_NAMES = ("C{j}'", "C{j}", "D{j}", "D{j}'")
LINE_PAUSES = (True, False, False, True)


def pulse(
    length: float,
    width: float,
    zeta: float,
    *,
    origin: Sequence[float] = (0.0, 0.0),
    yaw_deg: float = 0.0,
    p_offset: float,
    obstacles: Sequence[Mapping[str, Any]] = (),
    robot_length: float | None = None,
    inflate_radius: float | None = None,
    grid_resolution: float = GRID_RESOLUTION,
) -> CoveragePath:
    """Plan the pulse path over a ``length × width`` [m] area with line spacing ``zeta`` [m].

    ``origin`` [m] is the area's lower-left corner on the surface, ``yaw_deg`` [deg] its CCW
    rotation about it. ``p_offset >= robot_length/2`` [m]; ``robot_length`` and
    ``inflate_radius`` [m] default to ``RobotConfig().length`` and ``.half_diagonal``.
    ``obstacles`` (see :mod:`.obstacles`) are walked around with Bug2 on a grid of
    ``grid_resolution`` [m].
    """
    n = check_area(length, width, zeta)
    origin_t, yaw = check_origin(origin, yaw_deg)
    robot_l, radius = resolve_robot(robot_length, inflate_radius)
    p = check_offset("p_offset", p_offset, robot_l / 2, f"P_offset >= L/2, L = {robot_l} m")
    forward = np.array([-p, 0.0, length, length + p])
    local, names, kinds, scan_lines = [], [], [], []
    for i in range(1, n + 1):
        y = (i - 0.5) * zeta
        xs = forward if i % 2 else forward[::-1]
        patterns = FORWARD_NAMES if i % 2 else BACKWARD_NAMES
        local += [(x, y) for x in xs]
        names += [pat.format(j=(i + 1) // 2) for pat in patterns]
        kinds += ([SHIFT_KIND] if i > 1 else []) + list(LINE_KINDS)
        scan_lines.append([(xs[1], y), (xs[2], y)])
    return build_path(
        pattern="pulse", local=np.array(local), names=names, kinds=kinds,
        pause_points=list(LINE_PAUSES) * n, scan_lines_local=np.array(scan_lines),
        length=length, width=width, zeta=zeta, n_lines=n, origin=origin_t, yaw_deg=yaw,
        p_offset=p, s_offset=None, obstacles=obstacles, inflate_radius=radius,
        grid_resolution=grid_resolution, default_pause=PULSE_PAUSE,
    )
