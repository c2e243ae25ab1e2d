"""The strip charts above the text panel: F_VA with F_ref, |v| with v_ref, over the last
``CHART_WINDOW`` seconds, from the env's ``History`` (recorded every control step)."""

from __future__ import annotations

import numpy as np

from vortex_env.envs.render.history import F_REF, F_VA, SPEED, TIME, V_REF, History
from vortex_env.envs.render.layout import (
    CHART_H,
    CHART_TOP,
    CHART_WINDOW,
    FORCE_MIN_SPAN,
    MARGIN,
    SIZE,
    SPEED_MIN_TOP,
    C,
)


def draw_charts(pg, fonts, c, history: History) -> None:
    """Draw both charts side by side from the episode's samples (none before reset)."""
    h = history.samples
    if not len(h):
        return
    t_now = h[-1, TIME]
    t0 = max(0.0, t_now - CHART_WINDOW)
    h = h[np.searchsorted(h[:, TIME], t0):]
    width = (SIZE - 2 * MARGIN - 10) // 2
    specs = (("F_VA", "F_ref", "N", F_VA, F_REF), ("|v|", "v_ref", "m/s", SPEED, V_REF))
    for k, (name, ref, unit, i, j) in enumerate(specs):
        box = pg.Rect(MARGIN + k * (width + 10), CHART_TOP, width, CHART_H)
        _chart(pg, fonts, c, box, h, t0, name, ref, unit, i, j, k == 1)


def _chart(pg, fonts, c, box, h, t0, name, ref, unit, i, j, speed) -> None:
    """One chart in ``box``: column ``i`` of ``h`` (blue) against its reference ``j``
    (black); the speed chart starts at 0, the force chart is centred on its values."""
    pg.draw.rect(c, (255, 255, 255), box)
    pg.draw.rect(c, C["grid"], box, 1)
    x = box.left + 6
    for text, colour in ((name, C["scan"]), (" vs ", C["muted"]), (ref, C["text"]),
                         (f" [{unit}], last {CHART_WINDOW:g} s", C["muted"])):
        surf = fonts.text(fonts.small, text, colour)
        c.blit(surf, (x, box.top + 4))
        x += surf.get_width()
    vals = h[:, [i, j]]
    if speed:
        lo, hi = 0.0, max(SPEED_MIN_TOP, 1.15 * float(vals.max()))
    else:
        lo, hi = float(vals.min()), float(vals.max())
        mid, span = 0.5 * (lo + hi), max(FORCE_MIN_SPAN, 1.15 * (hi - lo))
        lo, hi = mid - 0.5 * span, mid + 0.5 * span
    fmt = "{:.2f}" if speed else "{:.1f}"
    label_w = 38
    plot = pg.Rect(box.left + label_w, box.top + 20, box.width - label_w - 6, box.height - 26)
    for v, y in ((hi, plot.top), (lo, plot.bottom)):
        surf = fonts.text(fonts.small, fmt.format(v), C["muted"])
        c.blit(surf, (plot.left - 4 - surf.get_width(), y - surf.get_height() // 2))
        pg.draw.line(c, C["grid"], (plot.left, y), (plot.right, y))
    if len(h) < 2:
        return
    stride = max(1, len(h) // plot.width)
    hs = h[::stride]
    xs = plot.left + (hs[:, TIME] - t0) / CHART_WINDOW * plot.width
    for col, colour, lw in ((j, C["text"], 1), (i, C["scan"], 2)):
        ys = plot.bottom - (hs[:, col] - lo) / (hi - lo) * plot.height
        pg.draw.lines(c, colour, False, np.column_stack([xs, ys]).tolist(), lw)
