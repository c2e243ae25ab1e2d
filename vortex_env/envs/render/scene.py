"""The static parts of a frame, drawn once per scenario: the background (panel, grid, scan
area, obstacles, scale bar, down-slope arrow, header, legend) and the planned path's layer."""

from __future__ import annotations

import math

import numpy as np

from vortex_env.envs.render.curved import inclination_deg, shade_inclination
from vortex_env.envs.render.hud import draw_header, draw_legend
from vortex_env.envs.render.layout import (
    GRID_STEP,
    SCAN_WIDTH,
    SIZE,
    TRANSIT_WIDTH,
    C,
    nice_length,
    surface_name,
)


def build_background(pg, fonts, view, env):
    """A ``SIZE`` x ``SIZE`` surface: panel with its grid, scan area, obstacles, scale bar,
    down-slope arrow (or 'floor' / 'ceiling'), header and legend."""
    bg = pg.Surface((SIZE, SIZE))
    bg.fill(C["bg"])
    x0, y0, x1, y1 = (float(v) for v in env.panel)
    (ax, ay), (bx, by) = view.px(x0, y1), view.px(x1, y0)
    panel = pg.Rect(round(ax), round(ay), round(bx - ax), round(by - ay))
    pg.draw.rect(bg, C["panel"], panel)
    shade_inclination(pg, fonts, bg, view, panel, env)  # a cylinder's local inclination
    for gx in np.arange(math.ceil(x0 / GRID_STEP), math.floor(x1 / GRID_STEP) + 1):
        u = view.px(gx * GRID_STEP, 0.0)[0]
        pg.draw.line(bg, C["grid"], (u, panel.top), (u, panel.bottom - 1))
    for gy in np.arange(math.ceil(y0 / GRID_STEP), math.floor(y1 / GRID_STEP) + 1):
        v = view.px(0.0, gy * GRID_STEP)[1]
        pg.draw.line(bg, C["grid"], (panel.left, v), (panel.right - 1, v))
    pg.draw.rect(bg, C["panel_edge"], panel, 2)
    path = env.path
    corners = view.pxa(path.corners)
    pg.draw.polygon(bg, C["area"], corners.tolist())
    _dashed_polygon(pg, bg, C["area_edge"], corners)
    from vortex_env.paths.obstacles import parse_obstacles

    for shape in parse_obstacles(path.obstacles):
        pg.draw.polygon(bg, C["obstacle"], view.pxa(shape.outline()).tolist())
    _draw_scale_bar(pg, fonts, bg, view, panel, x1 - x0)
    _draw_slope(pg, fonts, bg, panel, inclination_deg(env), env.episode_physics.sim.gravity)
    draw_header(fonts, bg, env)
    draw_legend(pg, fonts, bg)
    return bg


def build_path_layer(pg, fonts, view, path):
    """A transparent surface: transit segments thin grey, scan segments thick blue, the start
    marked."""
    layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
    wps = view.pxa(path.waypoints)
    scan = np.asarray(path.scan_segments, dtype=bool)
    for i in np.flatnonzero(~scan):
        pg.draw.line(layer, C["transit"], wps[i], wps[i + 1], TRANSIT_WIDTH)
    for i in np.flatnonzero(scan):
        pg.draw.line(layer, C["scan"], wps[i], wps[i + 1], SCAN_WIDTH)
    pg.draw.circle(layer, C["scan"], wps[0], 5, 2)
    label = fonts.small.render("start", True, C["scan"])
    layer.blit(label, (wps[0][0] - label.get_width() // 2, wps[0][1] + 7))
    return layer


def _dashed_polygon(pg, surf, colour, pts: np.ndarray, dash: float = 6.0) -> None:
    """The closed outline through ``pts`` [px], dashed (dashes and gaps about ``dash`` px)."""
    ring = np.vstack([pts, pts[:1]])
    for p, q in zip(ring[:-1], ring[1:], strict=True):
        d = float(np.hypot(*(q - p)))
        n = max(1, int(d / dash))
        for k in range(0, n, 2):
            a = p + (q - p) * (k / n)
            b = p + (q - p) * (min(k + 1, n) / n)
            pg.draw.line(surf, colour, a, b, 2)


def _draw_scale_bar(pg, fonts, surf, view, panel, span: float) -> None:
    """A 1-2-5 scale bar [m] in the panel's bottom-left corner; ``span`` is the panel width [m]."""
    length = nice_length(span)
    w = length * view.scale
    x, y = panel.left + 10, panel.bottom - 12
    pg.draw.line(surf, C["text"], (x, y), (x + w, y), 3)
    for u in (x, x + w):
        pg.draw.line(surf, C["text"], (u, y - 5), (u, y + 5), 2)
    text = fonts.small.render(f"{length:g} m", True, C["text"])
    surf.blit(text, (x + w + 6, y - text.get_height() // 2))


def _draw_slope(pg, fonts, surf, panel, inclination_deg: float, gravity: float) -> None:
    """Down-slope arrow (in the surface frame down-slope is -y) or 'floor' / 'ceiling';
    ``gravity`` [m/s^2] is the env's ``sim.gravity``."""
    name = surface_name(inclination_deg)
    if name in ("floor", "ceiling"):
        text = fonts.info.render(name, True, C["arrow"])
        surf.blit(text, (panel.right - text.get_width() - 10, panel.top + 8))
        return
    x, top, length = panel.right - 18, panel.top + 10, 46
    pg.draw.line(surf, C["arrow"], (x, top), (x, top + length), 4)
    pg.draw.polygon(surf, C["arrow"], [(x - 8, top + length - 10), (x + 8, top + length - 10),
                                       (x, top + length + 4)])
    a = math.radians(float(inclination_deg))
    for k, line in enumerate(("down-slope", f"g sin α = {gravity * math.sin(a):.1f} m/s²")):
        text = fonts.small.render(line, True, C["arrow"])
        surf.blit(text, (x - 14 - text.get_width(), top + 4 + 16 * k))
