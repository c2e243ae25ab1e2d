"""Coverage-path planners (paper Section III): pure geometry, numpy only.

Conventions
-----------
- Units: metres, seconds, degrees for ``yaw_deg``/``angle_deg``. Points are ``(x, y)`` in the
  surface plane.
- Scan area: a ``length`` (area-frame x) × ``width`` (area-frame y) rectangle; ``origin`` is its
  lower-left corner on the surface and the area is rotated by ``yaw_deg`` counter-clockwise about
  it: ``surface = origin + R(yaw) · local``.
- ``n = width / zeta`` scan lines (an integer); line ``i`` (1-based) lies at local
  ``y = (i − ½)·zeta`` and its scan segment spans local ``x ∈ [0, length]``.
- Sawtooth waypoints per line: ``A_i''``, ``A_i'``, ``A_i``, ``B_i``, ``B_i'``, ``B_i''`` at
  ``x = −p − s, −p, 0, length, length + p, length + p + s`` (``p = p_offset``,
  ``s = s_offset``), then backwards to ``A_{i+1}''``. Pulse: odd lines ``A_j', A_j, B_j, B_j'``
  in +x, even lines ``C_j', C_j, D_j, D_j'`` in −x (``j`` = line pair), joined by 90° turns.
  Names are ASCII: ``"A1''"``, ``"A1'"``, ``"A1"``, ...
- Segment kinds (``CoveragePath.kinds``, one per waypoint segment): ``scan`` (A→B, C→D),
  ``align`` (A'→A, C'→C), ``overrun`` (B→B', D→D'), and ``approach`` (A''→A'), ``runout``
  (B'→B''), ``return`` (backwards B''→A''_{i+1}) in the sawtooth, ``shift`` (turn to the next
  line) in the pulse. Only ``scan`` segments record.
- Obstacles (see :mod:`.obstacles`) are inflated by ``inflate_radius`` (robot half-diagonal).
  A segment that stays farther away is kept exactly; one that comes closer is replaced by a
  simplified Bug2 detour (occupancy grid of ``grid_resolution``). Detour vertices are named
  after the segment's start, ``"A1~1"``, ``"A1~2"``, ...; the pieces keep the segment's kind,
  but a piece off the straight segment has ``detour`` True and ``scan_segments`` False: the
  sensor does not scan off its line.
- ``CoveragePath.trajectory(ts, v_scan=..., v_transit=..., pause=...)``: points ``ts·v`` apart
  (``v_scan`` on scan stretches, ``v_transit`` elsewhere, including detours), labels ``scan``,
  ``transit``, ``pause``. Pauses are held at the sawtooth's A'', A', B', B'' (default 1 s) and,
  only when a pause is given, at the pulse's primed waypoints (default 0 s).
"""

from .bug2 import NEIGHBOURS, SIMPLIFY_TOLERANCE, bug2, simplify_cells
from .coverage import (
    DETOUR_SEPARATOR,
    GRID_RESOLUTION,
    PLAN_CLEARANCE_CELLS,
    CoveragePath,
    area_to_surface,
    surface_to_area,
)
from .grid import (
    Grid,
    cells_to_metres,
    line_cells,
    metres_to_cells,
    metres_to_coords,
    segment_cells,
    segment_free,
)
from .obstacles import Circle, Polygon, parse_obstacle, parse_obstacles, rasterise
from .preview import plot_path
from .pulse import PULSE_PAUSE, pulse
from .sawtooth import SAWTOOTH_PAUSE, sawtooth
from .trajectory import (
    LABEL_PAUSE,
    LABEL_SCAN,
    LABEL_TRANSIT,
    Trajectory,
    build_trajectory,
    pause_repeats,
)

__all__ = [
    "DETOUR_SEPARATOR",
    "GRID_RESOLUTION",
    "LABEL_PAUSE",
    "LABEL_SCAN",
    "LABEL_TRANSIT",
    "NEIGHBOURS",
    "PLAN_CLEARANCE_CELLS",
    "PULSE_PAUSE",
    "SAWTOOTH_PAUSE",
    "SIMPLIFY_TOLERANCE",
    "Circle",
    "CoveragePath",
    "Grid",
    "Polygon",
    "Trajectory",
    "area_to_surface",
    "bug2",
    "build_trajectory",
    "cells_to_metres",
    "line_cells",
    "metres_to_cells",
    "metres_to_coords",
    "parse_obstacle",
    "parse_obstacles",
    "pause_repeats",
    "plot_path",
    "pulse",
    "rasterise",
    "sawtooth",
    "segment_cells",
    "segment_free",
    "simplify_cells",
    "surface_to_area",
]
