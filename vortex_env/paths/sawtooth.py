"""The sawtooth coverage path (paper Section III-A, Fig. 2).

Per scan line ``i`` (area frame, ``y = (i − ½)·zeta``) the robot drives forwards through
``A_i'' → A_i' → A_i → B_i → B_i' → B_i''`` at ``x = −P_offset − S_offset, −P_offset, 0, S_L,
S_L + P_offset, S_L + P_offset + S_offset``, then backwards from ``B_i''`` to ``A_{i+1}''``.
Segment kinds: ``approach`` (A''→A'), ``align`` (A'→A), ``scan`` (A→B), ``overrun`` (B→B'),
``runout`` (B'→B''), ``return`` (B''→A''_{i+1}). It pauses at A'', A', B' and B''.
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

#: default pause T_p at the pause waypoints [s] (the paper preset, SPEC §7)
SAWTOOTH_PAUSE = 1.0

#: kinds of the five segments along one line, then of the return to the next line
LINE_KINDS = ("approach", "align", "scan", "overrun", "runout")
RETURN_KIND = "return"
#: waypoint name patterns along one line and whether the robot pauses there
LINE_NAMES = ("A{i}''", "A{i}'", "A{i}", "B{i}", "B{i}'", "B{i}''")
LINE_PAUSES = (True, True, False, False, True, True)


def sawtooth(
    length: float,
    width: float,
    zeta: float,
    *,
    origin: Sequence[float] = (0.0, 0.0),
    yaw_deg: float = 0.0,
    p_offset: float,
    s_offset: float,
    obstacles: Sequence[Mapping[str, Any]] = (),
    robot_length: float | None = None,
    inflate_radius: float | None = None,
    grid_resolution: float = GRID_RESOLUTION,
) -> CoveragePath:
    """Plan the sawtooth path over a ``length × width`` [m] area with line spacing ``zeta`` [m].

    ``origin`` [m] is the area's lower-left corner on the surface, ``yaw_deg`` [deg] its CCW
    rotation about it. ``p_offset >= robot_length/2`` and ``s_offset >= robot_length`` [m];
    ``robot_length`` and ``inflate_radius`` [m] default to ``RobotConfig().length`` and
    ``.half_diagonal``. ``obstacles`` (see :mod:`.obstacles`) are walked around with Bug2 on a
    grid of ``grid_resolution`` [m].
    """
    n = check_area(length, width, zeta)
    origin_t, yaw = check_origin(origin, yaw_deg)
    robot_l, radius = resolve_robot(robot_length, inflate_radius)
    p = check_offset("p_offset", p_offset, robot_l / 2, f"P_offset >= L/2, L = {robot_l} m")
    s = check_offset("s_offset", s_offset, robot_l, f"S_offset >= L, L = {robot_l} m")
    xs = np.array([-p - s, -p, 0.0, length, length + p, length + p + s])
    ys = (np.arange(1, n + 1) - 0.5) * zeta
    local = np.column_stack([np.tile(xs, n), np.repeat(ys, xs.size)])
    names = [pattern.format(i=i) for i in range(1, n + 1) for pattern in LINE_NAMES]
    kinds = [*LINE_KINDS]
    for _ in range(n - 1):
        kinds += [RETURN_KIND, *LINE_KINDS]
    scan_lines = np.stack([[[0.0, y], [length, y]] for y in ys])
    return build_path(
        pattern="sawtooth", local=local, names=names, kinds=kinds,
        pause_points=list(LINE_PAUSES) * n, scan_lines_local=scan_lines, length=length,
        width=width, zeta=zeta, n_lines=n, origin=origin_t, yaw_deg=yaw, p_offset=p,
        s_offset=s, obstacles=obstacles, inflate_radius=radius,
        grid_resolution=grid_resolution, default_pause=SAWTOOTH_PAUSE,
    )
