"""Drawing the env with pygame (imported lazily: only when a render mode is used).

Pixels exist only here; the rest of the project is in metres. A frame (``SIZE`` x ``SIZE``) shows:

* a header: scenario name, surface (floor / wall / ceiling / inclined, with alpha), tether model;
* the panel (light grey, with a 0.1 m grid and a scale bar), its down-slope arrow (none on a floor
  or ceiling: the word "floor" / "ceiling" instead), the scan area (pale blue), obstacles (dark);
* the planned path: scan segments thick blue, transit segments thin grey, the start marked;
* the coverage swept so far (the covered cells of the scan strips, green) and the robot's trail;
* the tether: a straight line anchor -> attachment point (lumped; red when taut) or the chain's
  links (chain), and the anchor;
* the reference point p_ref (red dot), the robot's footprint, its EDF (shaded by throttle), its
  four wheels (black; a lifted wheel hollow red) and heading arrow;
* a text panel: surface, F_VA / F_ref, throttle, speed / v_ref, segment, time, coverage, tether
  pull, and a colour legend.

Cost: the background (panel, grid, scan area, path, labels) is drawn once per scenario onto a
surface; the coverage cells and the trail are drawn incrementally onto layers, composed into a
cached surface only when a cell is newly covered; each frame blits that cache and draws the
tether, reference, robot and text (about 1 ms per frame at 600 x 600).

``rgb_array`` needs no display at all (surfaces and fonts only); ``human`` opens a pygame window
and falls back to SDL's dummy video driver (with a warning) where there is no display.

Where each part lives:

* ``layout``: frame size, positions [px], line widths, fonts, colours ``C``; ``surface_name``;
* ``geometry``: ``View``, the surface [m] to pixel mapping; the coverage cells' pixel quads;
* ``scene``: the background and the planned path's layer (drawn once per scenario);
* ``robot``: the tether, the robot and p_ref (drawn every frame);
* ``hud``: fonts and the text: header, legend, text panel; ``charts``: the strip charts;
* ``history``: ``History``, the samples (trail, charts) the env records every control step when
  it has a render mode, so that a frame does not depend on when earlier frames were drawn;
* ``renderer``: ``Renderer``, which owns pygame, the window and the layers and composes a frame.

Only ``renderer`` imports pygame (in ``Renderer.__init__``); the others take it as ``pg``.
"""

from vortex_env.envs.render.layout import (
    CHART_H,
    CHART_TOP,
    CHART_WINDOW,
    EDF_FRACTION,
    FLAT_TOL_DEG,
    FONT_HEADER,
    FONT_INFO,
    FONT_SMALL,
    FORCE_MIN_SPAN,
    GRID_STEP,
    HEADER_H,
    HISTORY_LEN,
    INFO_H,
    INFO_TOP,
    LEGEND_H,
    LEGEND_TOP,
    MARGIN,
    NODE_RADIUS,
    REF_RADIUS,
    SCAN_WIDTH,
    SIZE,
    SPEED_MIN_TOP,
    TRAIL_STEP_PX,
    TRAIL_WIDTH,
    TRANSIT_WIDTH,
    VIEW_BOTTOM,
    VIEW_TOP,
    WHEEL_WIDTH,
    C,
    surface_name,
)
from vortex_env.envs.render.renderer import Renderer

__all__ = [
    "C", "CHART_H", "CHART_TOP", "CHART_WINDOW", "EDF_FRACTION", "FLAT_TOL_DEG", "FONT_HEADER",
    "FONT_INFO", "FONT_SMALL", "FORCE_MIN_SPAN", "GRID_STEP", "HEADER_H", "HISTORY_LEN", "INFO_H",
    "INFO_TOP", "LEGEND_H", "LEGEND_TOP", "MARGIN", "NODE_RADIUS", "REF_RADIUS", "Renderer",
    "SCAN_WIDTH", "SIZE", "SPEED_MIN_TOP", "TRAIL_STEP_PX", "TRAIL_WIDTH", "TRANSIT_WIDTH",
    "VIEW_BOTTOM", "VIEW_TOP", "WHEEL_WIDTH", "surface_name",
]
