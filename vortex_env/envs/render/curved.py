"""Drawing a cylinder's unrolled surface: shaded by the local inclination, with its labels.

On a horizontal axis the inclination varies along y (the circumference): the panel is drawn in
bands from light (a floor, 0 deg) to dark (a ceiling, 180 deg), labelled every
``LABEL_STEP_DEG``; on a vertical axis it is a wall everywhere, one shade. A flat panel is left
as ``scene.py`` draws it.
"""

from __future__ import annotations

import math

from vortex_env.envs.render.layout import C, surface_text

#: panel colours at the floor (0 deg) and at the ceiling (180 deg); in between linear in alpha
SHADE_FLOOR, SHADE_CEILING = (246, 247, 240), (118, 128, 160)
#: inclination labels on a horizontal cylinder, every this many degrees [deg]
LABEL_STEP_DEG = 10.0
#: a band of shading every this many pixel rows [px]
BAND_PX = 2
#: no inclination label closer than this to the panel's top, or to its bottom (the scale bar) [px]
LABEL_CLEAR_TOP, LABEL_CLEAR_BOTTOM = 8, 26


def is_curved(env) -> bool:
    """True for a scenario on a cylinder."""
    return getattr(env.scenario, "surface", "flat") == "cylinder"


def _surface(env):
    world = getattr(env, "world", None)
    if world is not None:
        return world.surface
    from vortex_env.envs.surfaces import make_surface

    return make_surface(env.scenario, env.physics_cfg.sim.gravity)


def shade(alpha_deg: float) -> tuple[int, int, int]:
    """The panel colour at inclination ``alpha_deg`` [deg]."""
    t = min(1.0, max(0.0, alpha_deg / 180.0))
    return tuple(round(f + (c - f) * t) for f, c in zip(SHADE_FLOOR, SHADE_CEILING))


def shade_inclination(pg, fonts, surf, view, panel, env) -> None:
    """Fill the panel ``Rect`` [px] by the local inclination, with labels at its left edge."""
    if not is_curved(env):
        return
    s = _surface(env)
    if not s.varies:
        pg.draw.rect(surf, shade(90.0), panel)
        return
    scale = view.scale  # [px/m]
    for v in range(panel.top, panel.bottom, BAND_PX):
        y = (view.oy - (v + 0.5 * BAND_PX)) / scale  # the band's centre, surface y [m]
        alpha = math.degrees(s.inclination_at(0.0, y))
        pg.draw.rect(surf, shade(alpha), (panel.left, v, panel.width,
                                          min(BAND_PX, panel.bottom - v)))
    # labels where alpha crosses a multiple of LABEL_STEP_DEG
    y_top = (view.oy - panel.top) / scale
    y_bottom = (view.oy - panel.bottom) / scale
    a_top = math.degrees(s.inclination_at(0.0, y_top))
    a_bottom = math.degrees(s.inclination_at(0.0, y_bottom))
    lo, hi = sorted((a_top, a_bottom))
    k = math.ceil(lo / LABEL_STEP_DEG)
    while k * LABEL_STEP_DEG <= hi:
        a = k * LABEL_STEP_DEG
        # y of this inclination on the area's side of the crown: beta = alpha_c - kappa (y - y_c)
        y = s.center[1] + (s.alpha_center - math.radians(a)) / s.kappa
        v = view.oy - y * scale
        if panel.top + LABEL_CLEAR_TOP <= v <= panel.bottom - LABEL_CLEAR_BOTTOM:
            text = fonts.small.render(f"α {a:.0f}°", True, C["muted"])
            surf.blit(text, (panel.left + 4, v - text.get_height() // 2))
        k += 1


def inclination_deg(env) -> float:
    """The inclination [deg] the down-slope arrow is drawn for: the panel's, or on a cylinder
    the local inclination at the scan area's centre."""
    return math.degrees(env.scenario.alpha)


def header_text(env) -> str:
    """The header's surface: 'wall, α = 90°' or 'cylinder R 1.88 m, outside, horizontal axis'."""
    if not is_curved(env):
        return surface_text(env.scenario.inclination_deg)
    return _surface(env).describe()


def info_text(env) -> str:
    """The text panel's surface: the panel's, or on a cylinder the local inclination at the
    robot, e.g. 'α = 112° on R 1.88 m'."""
    if not is_curved(env):
        return surface_text(env.scenario.inclination_deg)
    s = _surface(env)
    x, y = env.world.robot.position
    return f"α = {math.degrees(s.inclination_at(x, y)):.0f}° on R {s.radius:g} m"
