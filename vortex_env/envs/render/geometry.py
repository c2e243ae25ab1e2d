"""Where things are on screen: the surface-to-pixel mapping and the coverage cells' pixel quads.

The surface frame is in metres with y up; the frame is in pixels with y down.
"""

from __future__ import annotations

import numpy as np

from vortex_env.envs.render.layout import MARGIN, SIZE, VIEW_BOTTOM, VIEW_TOP


class View:
    """Scale [px/m] and offset [px] fitting the panel (and the tether anchor) in the view area."""

    def __init__(self, panel, anchor) -> None:
        x0, y0, x1, y1 = (float(v) for v in panel)
        ax, ay = anchor
        x0, x1 = min(x0, ax), max(x1, ax)
        y0, y1 = min(y0, ay), max(y1, ay)
        w = SIZE - 2 * MARGIN
        h = VIEW_BOTTOM - VIEW_TOP
        self.scale = min(w / (x1 - x0), h / (y1 - y0))  # [px/m]
        self.ox = MARGIN + 0.5 * (w - self.scale * (x1 - x0)) - self.scale * x0
        self.oy = VIEW_TOP + 0.5 * (h - self.scale * (y1 - y0)) + self.scale * y1

    def px(self, x: float, y: float) -> tuple[float, float]:
        """Surface coordinates [m] to pixels (y up on the surface, down on screen)."""
        return (self.ox + x * self.scale, self.oy - y * self.scale)

    def pxa(self, pts) -> np.ndarray:
        """(N, 2) surface points [m] to (N, 2) pixel coordinates."""
        p = np.asarray(pts, dtype=float).reshape(-1, 2)
        return np.column_stack([self.ox + p[:, 0] * self.scale, self.oy - p[:, 1] * self.scale])


def cell_quads(task, view: View) -> np.ndarray:
    """(n_cells, 4, 2) pixel quads of every coverage cell of the scan strips (each
    cell_len x zeta), in the order of ``task.covered``."""
    cell = float(task.cfg.coverage_cell)
    half = 0.5 * float(task.zeta)
    quads = np.zeros((len(task.covered), 4, 2))
    for j in task.scan_segs.tolist():
        off, n = task.scan_cells(j)
        a, u, length = task.seg_a[j], task.seg_u[j], float(task.seg_len[j])
        nrm = np.array([-u[1], u[0]])
        s0 = np.arange(n) * cell
        s1 = np.minimum(s0 + cell, length)
        s1[-1] = length
        p0, p1 = a + s0[:, None] * u, a + s1[:, None] * u
        q = np.stack([p0 - half * nrm, p1 - half * nrm, p1 + half * nrm, p0 + half * nrm],
                     axis=1)
        quads[off:off + n] = view.pxa(q.reshape(-1, 2)).reshape(n, 4, 2)
    return quads
