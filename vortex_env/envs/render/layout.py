"""The frame's layout and colours: sizes and positions [px], line widths, fonts, colours.

Every number the drawing modules use lives here (or is derived from these); there is no pygame
in this module, so the layout can be read (e.g. by tests) without a display or pygame's fonts.
"""

from __future__ import annotations

import math

#: frame size [px]
SIZE = 600
#: outer margin, header strip, strip charts, text panel and legend heights [px]
MARGIN, HEADER_H, CHART_H, INFO_H, LEGEND_H = 10, 30, 88, 112, 24
#: top of the legend, the text panel and the charts; bottom of the panel view [px]
LEGEND_TOP = SIZE - LEGEND_H
INFO_TOP = LEGEND_TOP - INFO_H
CHART_TOP = INFO_TOP - 6 - CHART_H
VIEW_TOP, VIEW_BOTTOM = HEADER_H + 4, CHART_TOP - 6
#: time window of the strip charts [s], and the history buffer's initial length [samples]
CHART_WINDOW, HISTORY_LEN = 20.0, 4096
#: smallest y span of the force chart [N] and top of the speed chart's range [m/s]
FORCE_MIN_SPAN, SPEED_MIN_TOP = 2.0, 0.08
#: font sizes (pygame's default font, in its size units) of the header, text panel, small labels
FONT_HEADER, FONT_INFO, FONT_SMALL = 24, 21, 17
#: scan-segment and transit-segment line widths, trail width [px]
SCAN_WIDTH, TRANSIT_WIDTH, TRAIL_WIDTH = 4, 2, 1
#: reference-point radius, chain node radius [px]
REF_RADIUS, NODE_RADIUS = 6, 2
#: wheel drawn as a rectangle 2 r long and this wide [m]
WHEEL_WIDTH = 0.025
#: EDF circle radius as a fraction of the robot width [-]
EDF_FRACTION = 0.32
#: the robot's trail gets a new point when it has moved this far on screen [px]
TRAIL_STEP_PX = 1.5
#: grid spacing on the panel [m]
GRID_STEP = 0.1
#: inclinations closer than this to 0 or 180 deg count as floor / ceiling (no down-slope) [deg]
FLAT_TOL_DEG = 1e-6

#: rendered text surfaces kept before the text cache is emptied [-]
TEXT_CACHE_MAX = 512

#: colours (RGB, or RGBA for layers)
C = {
    "bg": (250, 250, 247), "panel": (226, 229, 235), "panel_edge": (120, 126, 140),
    "grid": (212, 216, 224), "area": (200, 220, 242), "area_edge": (90, 130, 190),
    "obstacle": (90, 90, 96), "scan": (25, 95, 205), "transit": (125, 125, 125),
    "covered": (40, 170, 80, 150), "trail": (45, 45, 45, 255), "ref": (225, 35, 35),
    "body": (246, 196, 96), "body_edge": (60, 50, 30), "wheel": (25, 25, 25),
    "lifted": (225, 30, 30), "heading": (15, 15, 15),
    "tether": (150, 95, 40), "taut": (215, 40, 40), "anchor": (50, 50, 50),
    "text": (25, 25, 30), "muted": (95, 95, 105), "info_bg": (238, 239, 243),
    "arrow": (170, 60, 30), "edf_lo": (235, 235, 235), "edf_hi": (60, 110, 200),
}


def surface_name(inclination_deg: float) -> str:
    """'floor', 'ceiling', 'wall' or 'slope' / 'overhang' for an inclination [deg]."""
    a = float(inclination_deg)
    if a <= FLAT_TOL_DEG:
        return "floor"
    if a >= 180.0 - FLAT_TOL_DEG:
        return "ceiling"
    if abs(a - 90.0) <= FLAT_TOL_DEG:
        return "wall"
    return "slope" if a < 90.0 else "overhang"


def surface_text(inclination_deg: float) -> str:
    """The surface and its inclination, e.g. 'wall, α = 90°'."""
    a = float(inclination_deg)
    return f"{surface_name(a)}, α = {a:g}°"


def nice_length(span: float) -> float:
    """A 1-2-5 length near a fifth of ``span`` for the scale bar [m]."""
    target = max(span / 5.0, 1e-6)
    e = 10.0 ** math.floor(math.log10(target))
    for m in (5.0, 2.0, 1.0):
        if m * e <= target:
            return m * e
    return e
