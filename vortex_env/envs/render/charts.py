"""The strip charts above the text panel: F_VA with F_ref, |v| with v_ref, over the last
``CHART_WINDOW`` seconds, from a history recorded once per simulated time."""

from __future__ import annotations

import numpy as np

from vortex_env.envs.render.layout import (
    CHART_H,
    CHART_TOP,
    CHART_WINDOW,
    FORCE_MIN_SPAN,
    HISTORY_LEN,
    MARGIN,
    SIZE,
    SPEED_MIN_TOP,
    C,
)


class History:
    """Samples (time [s], F_VA [N], F_ref [N], |v| [m/s], v_ref [m/s]) of the episode; when
    full, the older half is dropped."""

    def __init__(self) -> None:
        self.hist = np.zeros((HISTORY_LEN, 5))  # time, F_VA, F_ref, |v|, v_ref
        self.n_hist = 0

    def clear(self) -> None:
        self.n_hist = 0

    def record(self, env) -> None:
        """Append the current sample (once per simulated time)."""
        world, task = env.world, env.task
        t = float(world.time)
        n = self.n_hist
        if n and self.hist[n - 1, 0] == t:
            return
        if n == HISTORY_LEN:  # keep the newer half
            half = HISTORY_LEN // 2
            self.hist[:half] = self.hist[half:]
            n = half
        self.hist[n] = (t, float(world.edf.force), float(env.f_ref),
                        abs(float(world.robot.forward_speed())), float(task.v_ref[task.idx]))
        self.n_hist = n + 1


def draw_charts(pg, fonts, c, env, history: History) -> None:
    """Record the current sample, then draw both charts side by side (none before reset)."""
    if env.world is None:
        return
    history.record(env)
    h = history.hist[: history.n_hist]
    t_now = h[-1, 0]
    t0 = max(0.0, t_now - CHART_WINDOW)
    h = h[np.searchsorted(h[:, 0], t0):]
    width = (SIZE - 2 * MARGIN - 10) // 2
    specs = (("F_VA", "F_ref", "N", 1, 2), ("|v|", "v_ref", "m/s", 3, 4))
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
    xs = plot.left + (hs[:, 0] - t0) / CHART_WINDOW * plot.width
    for col, colour, lw in ((j, C["text"], 1), (i, C["scan"], 2)):
        ys = plot.bottom - (hs[:, col] - lo) / (hi - lo) * plot.height
        pg.draw.lines(c, colour, False, np.column_stack([xs, ys]).tolist(), lw)
