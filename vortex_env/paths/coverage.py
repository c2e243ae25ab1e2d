"""The coverage path shared by the sawtooth and pulse planners: area frame, checks, detours.

The planners lay out their waypoints in the area frame; :func:`build_path` maps them onto the
surface, checks them against the obstacles and replaces every segment that comes within
``inflate_radius`` of an obstacle with a Bug2 detour on an occupancy grid covering that segment
and the obstacles it can reach (so a large area with a few obstacles stays cheap).

Clearances: the grid marks a cell occupied when any point of it is within ``inflate_radius`` of
an obstacle (conservative rasterising); the boundary follower keeps ``PLAN_CLEARANCE_CELLS``
more, which leaves room for the simplified detour to cut corners while staying in free cells.
A detour's end waypoints therefore need ``inflate_radius + (PLAN_CLEARANCE_CELLS + √2)·h`` of
clearance (``h`` = ``grid_resolution``), else ValueError.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vortex_env.config import RobotConfig, check_range

from .bug2 import SIMPLIFY_TOLERANCE, bug2_cells, simplify_cells
from .grid import Grid, segment_cells, segment_free
from .obstacles import Shape, distance_field, occupancy_from_field, parse_obstacles
from .trajectory import Trajectory, build_trajectory

#: default occupancy-grid cell size [m]
GRID_RESOLUTION = 0.01
#: extra clearance the boundary follower keeps from the inflated obstacles, room for the
#: simplified detour to cut corners [cells]
PLAN_CLEARANCE_CELLS = 2.0
#: free cells kept between the grid border and the path or the obstacles' planning zone [cells]
GRID_MARGIN_CELLS = 4
#: relative tolerance of "width / zeta is an integer" [-]
INTEGER_RTOL = 1e-9
#: half the diagonal of a unit cell [cells]
HALF_CELL_DIAGONAL = math.sqrt(2.0) / 2.0

SCAN = "scan"
#: separator between a waypoint's name and its detour vertex number ("A1~1")
DETOUR_SEPARATOR = "~"


def area_to_surface(local: np.ndarray, origin: Sequence[float], yaw_deg: float) -> np.ndarray:
    """Area-frame points ``(M, 2)`` [m] → surface: rotate by ``yaw_deg`` [deg] CCW, add origin."""
    a = math.radians(yaw_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return np.asarray(origin, dtype=float) + np.asarray(local, dtype=float) @ rot.T


def surface_to_area(points: np.ndarray, origin: Sequence[float], yaw_deg: float) -> np.ndarray:
    """Surface points ``(M, 2)`` [m] → area frame (inverse of :func:`area_to_surface`)."""
    a = math.radians(yaw_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return (np.asarray(points, dtype=float) - np.asarray(origin, dtype=float)) @ rot


def check_area(length: float, width: float, zeta: float) -> int:
    """Validate the area and line spacing [m]; return the number of scan lines ``width/zeta``."""
    length = check_range("length", length, 0.0, lo_open=True, hi_open=True)
    width = check_range("width", width, 0.0, lo_open=True, hi_open=True)
    zeta = check_range("zeta", zeta, 0.0, width, lo_open=True)
    ratio = width / zeta
    n = round(ratio)
    if abs(ratio - n) > INTEGER_RTOL * ratio:
        raise ValueError(
            f"zeta={zeta!r} must divide width={width!r} into a whole number of scan lines "
            f"(width/zeta = {ratio:.9g}); allowed zeta = width/n for an integer n >= 1"
        )
    return int(n)


def check_origin(origin: Sequence[float], yaw_deg: float) -> tuple[tuple[float, float], float]:
    """Validate the area origin [m] and yaw [deg]."""
    try:
        o = np.asarray(origin, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"origin={origin!r} must be an (x, y) pair of numbers") from None
    if o.shape != (2,) or not np.all(np.isfinite(o)):
        raise ValueError(f"origin={origin!r} must be a finite (x, y) pair [m]")
    yaw = check_range("yaw_deg", yaw_deg, hi_open=True)
    return (float(o[0]), float(o[1])), yaw


def resolve_robot(
    robot_length: float | None, inflate_radius: float | None
) -> tuple[float, float]:
    """The robot length L [m] and obstacle inflation radius [m]; None → from ``RobotConfig()``."""
    robot = RobotConfig()
    length = robot.length if robot_length is None else robot_length
    radius = robot.half_diagonal if inflate_radius is None else inflate_radius
    length = check_range("robot_length", length, 0.0, lo_open=True, hi_open=True)
    radius = check_range("inflate_radius", radius, 0.0, hi_open=True)
    return length, radius


def check_offset(name: str, value: float, minimum: float, rule: str) -> float:
    """``value`` [m] as float if finite and ``>= minimum``, else ValueError with the rule."""
    try:
        return check_range(name, value, minimum, hi_open=True)
    except ValueError as err:
        raise ValueError(f"{err} ({rule})") from None


@dataclass(frozen=True, eq=False)
class CoveragePath:
    """A planned coverage path on the surface.

    Per waypoint (``N``): ``waypoints`` ``(N, 2)`` [m] in travel order, ``names``, and
    ``pause_points`` (``(N,)`` bool, where ``trajectory`` holds the pause). Per segment
    (``N − 1``, waypoint ``i`` → ``i + 1``): ``kinds``, ``scan_segments`` (True on scan stretches
    that lie on their scan line) and ``detour`` (True on Bug2 detour pieces off the straight
    segment). ``scan_lines`` ``(n_lines, 2, 2)`` holds each nominal scan segment's start and end
    in travel order [m]; ``corners`` ``(4, 2)`` the area's corners (local (0, 0), (L, 0), (L, W),
    (0, W)) [m]. ``default_pause`` [s] is what ``trajectory`` uses when ``pause`` is None.
    """

    pattern: str  # "sawtooth" or "pulse"
    waypoints: np.ndarray  # (N, 2) surface coordinates, travel order [m]
    names: tuple[str, ...]  # (N,) waypoint names ("A1''", "A1~1", ...)
    kinds: tuple[str, ...]  # (N - 1,) segment kinds ("scan", "align", ...)
    scan_segments: np.ndarray  # (N - 1,) bool: the segment scans on its scan line
    detour: np.ndarray  # (N - 1,) bool: the segment is a Bug2 piece off the straight segment
    pause_points: np.ndarray  # (N,) bool: the trajectory pauses at the waypoint
    scan_lines: np.ndarray  # (n_lines, 2, 2) nominal scan segments' start and end [m]
    corners: np.ndarray  # (4, 2) the area's corners on the surface [m]
    origin: tuple[float, float]  # the area's lower-left corner on the surface [m]
    yaw_deg: float  # the area's CCW rotation about origin [deg]
    length: float  # area length along the scan lines (area-frame x) [m]
    width: float  # area width across the scan lines (area-frame y) [m]
    zeta: float  # scan-line spacing [m]
    n_lines: int  # number of scan lines, width / zeta [-]
    p_offset: float  # align / overrun distance before and after each scan segment [m]
    s_offset: float | None  # sawtooth approach / runout distance beyond p_offset [m] (pulse: None)
    obstacles: tuple[dict, ...]  # normalised obstacle dicts (.obstacles): [m], angle_deg [deg]
    inflate_radius: float  # obstacle inflation radius (robot half-diagonal by default) [m]
    default_pause: float  # pause held at pause_points when trajectory(pause=None) [s]

    @property
    def segment_lengths(self) -> np.ndarray:
        """Length of each waypoint segment ``(N − 1,)`` [m]."""
        return np.hypot(*np.diff(self.waypoints, axis=0).T)

    def trajectory(
        self,
        ts: float,
        *,
        v_scan: float,
        v_transit: float | None = None,
        pause: float | None = None,
    ) -> Trajectory:
        """The time-indexed trajectory at period ``ts`` [s] (see :mod:`.trajectory`).

        ``v_scan`` [m/s] on scan stretches, ``v_transit`` [m/s] (default ``v_scan``) elsewhere;
        ``pause`` [s] (default ``default_pause``) is held at every ``pause_points`` waypoint.
        """
        return build_trajectory(
            self.waypoints,
            kinds=self.kinds,
            scan=self.scan_segments,
            pause_points=self.pause_points,
            ts=ts,
            v_scan=v_scan,
            v_transit=v_transit,
            pause=self.default_pause if pause is None else pause,
        )

    def plot(self, ax: Any = None, trajectory: Trajectory | None = None) -> Any:
        """Preview plot (matplotlib, imported lazily); see :func:`.preview.plot_path`."""
        from .preview import plot_path

        return plot_path(self, ax=ax, trajectory=trajectory)


def _check_waypoints(shapes: Sequence[Shape], points: np.ndarray, names: Sequence[str],
                     inflate_radius: float) -> None:
    for k, shape in enumerate(shapes):
        d = shape.distance(points)
        bad = np.flatnonzero(d <= inflate_radius)
        if bad.size:
            i = int(bad[0])
            raise ValueError(
                f"obstacles[{k}] ({shape.spec['type']}) covers waypoint {names[i]} at "
                f"({points[i, 0]:.4g}, {points[i, 1]:.4g}) m: clearance {d[i]:.4g} m, allowed "
                f"> inflate_radius = {inflate_radius:.4g} m"
            )


@dataclass(frozen=True)
class _Planner:
    grid: Grid
    plan_occ: np.ndarray  # occupancy the boundary follower avoids
    check_occ: np.ndarray  # conservative occupancy of the inflated obstacles
    required: float  # waypoint clearance needed to start or end a detour [m]


def _make_planner(shapes: Sequence[Shape], p: np.ndarray, q: np.ndarray, inflate_radius: float,
                  resolution: float) -> _Planner:
    """The grid for one detour: the segment's box grown by every obstacle whose planning zone
    overlaps it, until no more do (the boundary follower never leaves such a cluster)."""
    h = resolution
    check_clear = inflate_radius + h * HALF_CELL_DIAGONAL
    plan_clear = check_clear + h * PLAN_CLEARANCE_CELLS
    margin = GRID_MARGIN_CELLS * h
    lo, hi = np.minimum(p, q), np.maximum(p, q)
    zones = [(b[0] - plan_clear, b[1] + plan_clear) for b in (s.bbox() for s in shapes)]
    used = [False] * len(shapes)
    grown = True
    while grown:
        grown = False
        for k, (zlo, zhi) in enumerate(zones):
            if not used[k] and np.all(zlo <= hi + margin) and np.all(zhi >= lo - margin):
                used[k], grown = True, True
                lo, hi = np.minimum(lo, zlo), np.maximum(hi, zhi)
    grid = Grid.covering(lo - margin, hi + margin, h)
    field = distance_field([s for s, u in zip(shapes, used, strict=True) if u], grid, plan_clear)
    return _Planner(grid, occupancy_from_field(field, plan_clear),
                    occupancy_from_field(field, check_clear), plan_clear + h * HALF_CELL_DIAGONAL)


def plan_segment(planner: _Planner, p: np.ndarray, q: np.ndarray,
                 names: tuple[str, str]) -> tuple[np.ndarray, np.ndarray]:
    """Bug2 detour from ``p`` to ``q`` [m]: its vertices ``(M, 2)`` [m] (``p`` and ``q`` exact)
    and, per vertex, whether it lies exactly on the straight segment ``p q``."""
    grid = planner.grid
    pc, qc = grid.to_coords(np.stack([p, q]))
    mline, t_mid = segment_cells(pc, qc)
    for name, cell in zip(names, (mline[0], mline[-1]), strict=True):
        if planner.plan_occ[cell[1], cell[0]]:
            raise ValueError(
                f"waypoint {name} is too close to an obstacle to plan a detour around it: "
                f"allowed clearance > {planner.required:.4g} m (inflate_radius + "
                f"{PLAN_CLEARANCE_CELLS:g} cells + one cell diagonal)"
            )
    try:
        cells, on_line = bug2_cells(planner.plan_occ, tuple(mline[0]), tuple(mline[-1]), mline)
    except ValueError as err:
        raise ValueError(f"no obstacle-free path from {names[0]} to {names[1]}: {err}") from None
    if on_line.all():
        return np.stack([p, q]), np.ones(2, dtype=bool)
    # m-line cells sit on the exact segment (mid-stretch inside the cell), the rest on centres
    t_of = {tuple(c): t for c, t in zip(mline.tolist(), t_mid, strict=True)}
    t = np.array([t_of[tuple(c)] if o else np.nan for c, o in zip(cells.tolist(), on_line,
                                                                  strict=True)])
    t[0], t[-1] = 0.0, 1.0
    coords = np.where(on_line[:, None], pc + t[:, None] * (qc - pc), cells.astype(float))
    changed = True
    while changed:  # an exact point may clip a corner cell: fall back to the cell centre
        changed = False
        # two exact points lie on the free m-line, two centres are neighbours: check the rest
        for i in np.flatnonzero(on_line[:-1] != on_line[1:]):
            if segment_free(planner.check_occ, coords[i], coords[i + 1]):
                continue
            for j in (i, i + 1):
                if 0 < j < len(coords) - 1 and on_line[j]:
                    coords[j], on_line[j], changed = cells[j], False, True
    ends = on_line & ~(np.r_[True, on_line[:-1]] & np.r_[on_line[1:], True])
    ends[[0, -1]] = True
    kept = simplify_cells(coords, planner.check_occ, tolerance=SIMPLIFY_TOLERANCE, keep=ends)
    pts = np.where(on_line[kept, None], p + t[kept, None] * (q - p), grid.to_metres(coords[kept]))
    pts[0], pts[-1] = p, q
    return pts, on_line[kept]


def build_path(
    *,
    pattern: str,
    local: np.ndarray,
    names: Sequence[str],
    kinds: Sequence[str],
    pause_points: Sequence[bool],
    scan_lines_local: np.ndarray,
    length: float,
    width: float,
    zeta: float,
    n_lines: int,
    origin: tuple[float, float],
    yaw_deg: float,
    p_offset: float,
    s_offset: float | None,
    obstacles: Sequence[Mapping[str, Any]] | None,
    inflate_radius: float,
    grid_resolution: float,
    default_pause: float,
) -> CoveragePath:
    """Map area-frame waypoints onto the surface and route every segment around obstacles.

    A segment farther than ``inflate_radius`` from every obstacle is kept exactly; one that
    comes closer is replaced with a simplified Bug2 detour whose vertices are named
    ``"<start name>~1"``, ``"~2"``, ...; the pieces keep the segment's kind, are flagged
    ``detour`` when they leave the straight segment and then do not scan.
    """
    check_range("grid_resolution", grid_resolution, 0.0, lo_open=True, hi_open=True)
    shapes = parse_obstacles(obstacles)
    points = area_to_surface(local, origin, yaw_deg)
    _check_waypoints(shapes, points, names, inflate_radius)
    out_pts, out_names, out_pause = [points[:1]], [names[0]], [bool(pause_points[0])]
    out_kinds: list[str] = []
    out_scan: list[bool] = []
    out_detour: list[bool] = []
    for i in range(len(points) - 1):
        p, q = points[i], points[i + 1]
        if any(s.segment_distance(p, q) <= inflate_radius for s in shapes):
            planner = _make_planner(shapes, p, q, inflate_radius, grid_resolution)
            pts, on_line = plan_segment(planner, p, q, (names[i], names[i + 1]))
        else:
            pts, on_line = np.stack([p, q]), np.ones(2, dtype=bool)
        straight = on_line[:-1] & on_line[1:]
        m = len(pts) - 1
        out_pts.append(pts[1:])
        out_names += [f"{names[i]}{DETOUR_SEPARATOR}{j}" for j in range(1, m)] + [names[i + 1]]
        out_kinds += [kinds[i]] * m
        out_scan += list(straight & (kinds[i] == SCAN))
        out_detour += list(~straight)
        out_pause += [False] * (m - 1) + [bool(pause_points[i + 1])]
    corners = area_to_surface(np.array([[0, 0], [length, 0], [length, width], [0, width]]),
                              origin, yaw_deg)
    scan_lines = area_to_surface(np.asarray(scan_lines_local).reshape(-1, 2), origin,
                                 yaw_deg).reshape(-1, 2, 2)
    arrays = [np.vstack(out_pts), np.array(out_scan, dtype=bool), np.array(out_detour, dtype=bool),
              np.array(out_pause, dtype=bool), scan_lines, corners]
    for a in arrays:
        a.setflags(write=False)
    wp, scan, detour, pause, scan_lines, corners = arrays
    return CoveragePath(
        pattern=pattern, waypoints=wp, names=tuple(out_names), kinds=tuple(out_kinds),
        scan_segments=scan, detour=detour, pause_points=pause, scan_lines=scan_lines,
        corners=corners, origin=origin, yaw_deg=yaw_deg, length=float(length),
        width=float(width), zeta=float(zeta), n_lines=n_lines, p_offset=p_offset,
        s_offset=s_offset, obstacles=tuple(s.spec for s in shapes),
        inflate_radius=inflate_radius, default_pause=default_pause,
    )
