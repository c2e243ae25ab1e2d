"""Obstacles on the surface: parsing, distances and rasterising onto an occupancy grid.

An obstacle is a dict in surface coordinates [m]:

- ``{"type": "circle", "center": (x, y), "radius": r}``
- ``{"type": "rect", "center": (x, y), "size": (w, h), "angle_deg": a}`` (``angle_deg``
  optional, counter-clockwise [deg], default 0)
- ``{"type": "polygon", "points": [(x, y), ...]}`` (at least 3 vertices, non-zero area, simple:
  concave is fine, its edges may not cross; the physics splits it into convex pieces)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vortex_env.config import check_range, unknown_key_error

from .grid import Grid

#: vertices of a circle's outline when drawn [-]
CIRCLE_OUTLINE_VERTICES = 72

#: allowed keys per obstacle type, the required ones first
_REQUIRED = {"circle": ("center", "radius"), "rect": ("center", "size"), "polygon": ("points",)}
_OPTIONAL = {"circle": (), "rect": ("angle_deg",), "polygon": ()}


def _point_segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] from each of ``points`` (M, 2) to the segment ``a b``."""
    ab = b - a
    denom = float(ab @ ab)
    ap = points - a
    t = np.zeros(points.shape[0]) if denom == 0.0 else np.clip(ap @ ab / denom, 0.0, 1.0)
    return np.hypot(*(ap - t[:, None] * ab).T)


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _self_intersection(pts: np.ndarray) -> tuple[int, int] | None:
    """The first pair of non-adjacent edges (i, j) of the closed polygon that touch, or None."""
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:  # the closing edge shares vertex 0 with edge 0
                continue
            c, d = pts[j], pts[(j + 1) % n]
            d1, d2 = _cross(b - a, c - a), _cross(b - a, d - a)
            d3, d4 = _cross(d - c, a - c), _cross(d - c, b - c)
            if d1 * d2 <= 0 and d3 * d4 <= 0 and _boxes_overlap(a, b, c, d):
                return i, j
    return None


def _boxes_overlap(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> bool:
    """Whether the bounding boxes of segments a-b and c-d overlap (for collinear segments)."""
    return bool(np.all(np.minimum(a, b) <= np.maximum(c, d))
                and np.all(np.minimum(c, d) <= np.maximum(a, b)))


@dataclass(frozen=True, eq=False)
class Circle:
    """A disc obstacle; ``spec`` is the normalised dict it came from."""

    center: np.ndarray  # (2,) [m]
    radius: float  # [m]
    spec: dict

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance [m] from each point (M, 2) to the disc (0 inside)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.maximum(np.hypot(*(p - self.center).T) - self.radius, 0.0)

    def segment_distance(self, p: np.ndarray, q: np.ndarray) -> float:
        """Smallest distance [m] between the segment ``p q`` and the disc."""
        pa, qa = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
        d = _point_segment_distance(self.center[None, :], pa, qa)
        return max(float(d[0]) - self.radius, 0.0)

    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower-left and upper-right corners [m] of the bounding box."""
        return self.center - self.radius, self.center + self.radius

    def outline(self) -> np.ndarray:
        """Closed outline vertices (V, 2) [m] for drawing."""
        a = np.linspace(0.0, 2.0 * math.pi, CIRCLE_OUTLINE_VERTICES + 1)
        return self.center + self.radius * np.column_stack([np.cos(a), np.sin(a)])


@dataclass(frozen=True, eq=False)
class Polygon:
    """A simple-polygon obstacle (a ``rect`` becomes one); ``spec`` is its normalised dict."""

    vertices: np.ndarray  # (V, 2) [m]
    spec: dict

    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        return self.vertices, np.roll(self.vertices, -1, axis=0)

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Even-odd inside test for each point (M, 2)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        inside = np.zeros(p.shape[0], dtype=bool)
        for a, b in zip(*self._edges(), strict=True):
            if a[1] == b[1]:
                continue
            crosses = (a[1] > p[:, 1]) != (b[1] > p[:, 1])
            x_at = a[0] + (p[:, 1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            inside ^= crosses & (p[:, 0] < x_at)
        return inside

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance [m] from each point (M, 2) to the polygon (0 inside)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        d = np.full(p.shape[0], np.inf)
        for a, b in zip(*self._edges(), strict=True):
            d = np.minimum(d, _point_segment_distance(p, a, b))
        return np.where(self.contains(p), 0.0, d)

    def segment_distance(self, p: np.ndarray, q: np.ndarray) -> float:
        """Smallest distance [m] between the segment ``p q`` and the polygon."""
        pa, qa = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
        if self.contains(pa[None, :])[0]:
            return 0.0
        a, b = self._edges()
        d1, d2 = _cross(qa - pa, a - pa), _cross(qa - pa, b - pa)
        d3, d4 = _cross(b - a, pa - a), _cross(b - a, qa - a)
        if np.any((d1 * d2 < 0) & (d3 * d4 < 0)):
            return 0.0
        ends = np.stack([pa, qa])
        best = min(
            float(_point_segment_distance(ends, ai, bi).min()) for ai, bi in zip(a, b, strict=True)
        )
        return min(best, float(_point_segment_distance(self.vertices, pa, qa).min()))

    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower-left and upper-right corners [m] of the bounding box."""
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def outline(self) -> np.ndarray:
        """Closed outline vertices (V + 1, 2) [m] for drawing."""
        return np.vstack([self.vertices, self.vertices[:1]])


Shape = Circle | Polygon


def _vector(where: str, value: Any, n: int | None = None) -> np.ndarray:
    """``value`` as a finite float array of shape (2,) or (n, 2), else ValueError naming it."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where}={value!r} must be numbers") from None
    want = (2,) if n is None else None
    if (want and a.shape != want) or (want is None and (a.ndim != 2 or a.shape[1] != 2)):
        what = "an (x, y) pair" if want else "a list of (x, y) pairs"
        raise ValueError(f"{where}={value!r} must be {what}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{where}={value!r} must be finite")
    return a


def parse_obstacle(spec: Mapping[str, Any], index: int = 0) -> Shape:
    """One obstacle dict → :class:`Circle` or :class:`Polygon`; ValueError names what is wrong."""
    where = f"obstacles[{index}]"
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where}={spec!r} must be a dict with a 'type'")
    kind = spec.get("type")
    if kind not in _REQUIRED:
        raise ValueError(
            f"{where}: unknown obstacle type {kind!r}; choose one of {sorted(_REQUIRED)}"
        )
    valid = ("type", *_REQUIRED[kind], *_OPTIONAL[kind])
    for key in spec:
        if key not in valid:
            raise unknown_key_error(f"{where} ({kind}) key", key, list(valid))
    for key in _REQUIRED[kind]:
        if key not in spec:
            raise ValueError(f"{where} ({kind}) is missing the key {key!r}")
    if kind == "circle":
        c = _vector(f"{where}.center", spec["center"])
        r = check_range(f"{where}.radius", spec["radius"], 0.0, lo_open=True, hi_open=True)
        return Circle(c, r, {"type": kind, "center": tuple(c.tolist()), "radius": r})
    if kind == "rect":
        c = _vector(f"{where}.center", spec["center"])
        size = _vector(f"{where}.size", spec["size"])
        for axis, s in zip("wh", size, strict=True):
            check_range(f"{where}.size[{axis}]", s, 0.0, lo_open=True)
        ang = check_range(f"{where}.angle_deg", spec.get("angle_deg", 0.0), hi_open=True)
        ca, sa = math.cos(math.radians(ang)), math.sin(math.radians(ang))
        half = 0.5 * size * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
        verts = c + half @ np.array([[ca, sa], [-sa, ca]])
        norm = {"type": kind, "center": tuple(c.tolist()), "size": tuple(size.tolist()),
                "angle_deg": ang}
        return Polygon(verts, norm)
    pts = _vector(f"{where}.points", spec["points"], n=-1)
    if pts.shape[0] < 3:
        raise ValueError(f"{where}.points has {pts.shape[0]} vertices; allowed >= 3")
    rel = pts - pts[0]  # the shoelace sum about a vertex: exact far from the origin too
    area = 0.5 * float(np.sum(_cross(rel, np.roll(rel, -1, axis=0))))
    if area == 0.0:
        raise ValueError(f"{where}.points enclose no area")
    crossing = _self_intersection(pts)
    if crossing is not None:
        raise ValueError(f"{where}.points: edges {crossing[0]} and {crossing[1]} cross; a polygon "
                         "obstacle must be simple (concave is fine, self-intersecting is not)")
    return Polygon(pts, {"type": kind, "points": tuple(map(tuple, pts.tolist()))})


def parse_obstacles(obstacles: Sequence[Mapping[str, Any]] | None) -> tuple[Shape, ...]:
    """Parse a sequence of obstacle dicts (see the module docstring)."""
    if obstacles is None:
        return ()
    if isinstance(obstacles, Mapping):
        raise ValueError("obstacles must be a sequence of dicts, got a single dict")
    return tuple(parse_obstacle(o, i) for i, o in enumerate(obstacles))


def distance_field(shapes: Sequence[Shape], grid: Grid, max_distance: float) -> np.ndarray:
    """Distance [m] from each cell centre to the nearest shape, ``inf`` beyond ``max_distance``.

    Only the cells within ``max_distance`` of a shape's bounding box are evaluated.
    """
    field = np.full(grid.shape, np.inf)
    ny, nx = grid.shape
    h = grid.resolution
    for shape in shapes:
        lo, hi = shape.bbox()
        (c0, r0), (c1, r1) = grid.to_cells(np.stack([lo - max_distance, hi + max_distance]))
        c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, nx - 1), min(r1, ny - 1)
        if c0 > c1 or r0 > r1:
            continue
        xs = grid.origin[0] + (np.arange(c0, c1 + 1) + 0.5) * h
        ys = grid.origin[1] + (np.arange(r0, r1 + 1) + 0.5) * h
        gx, gy = np.meshgrid(xs, ys)
        d = shape.distance(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
        window = field[r0 : r1 + 1, c0 : c1 + 1]
        np.minimum(window, np.where(d <= max_distance, d, np.inf), out=window)
    return field


def occupancy_from_field(field: np.ndarray, clearance: float) -> np.ndarray:
    """Cells whose centre lies within ``clearance`` [m] of a shape, plus the grid border."""
    occ = field <= clearance
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    return occ


def rasterise(
    obstacles: Sequence[Mapping[str, Any] | Shape], grid: Grid, inflate_radius: float
) -> np.ndarray:
    """Occupancy (rows, cols) of ``obstacles`` inflated by ``inflate_radius`` [m].

    Conservative: a cell is occupied when any part of it comes within ``inflate_radius`` of an
    obstacle (its centre within ``inflate_radius + resolution·√2/2``), so every point of a free
    cell is clear of the inflated obstacles. The border cells are occupied too.
    """
    shapes = [o if isinstance(o, Circle | Polygon) else parse_obstacle(o, i)
              for i, o in enumerate(obstacles)]
    clearance = inflate_radius + grid.resolution * math.sqrt(2.0) / 2.0
    return occupancy_from_field(distance_field(shapes, grid, clearance), clearance)
