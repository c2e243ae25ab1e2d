"""A seeded, smooth random field of the wheel-surface friction over a panel (``ContactConfig``).

``mu(x, y) = mu_nominal * (1 + variation * f(x, y))``: ``f`` is a sum of ``MODES`` plane waves of
one wavelength, random directions and phases, scaled to unit variance (each wave of random phase
has variance 1/2). It is tabulated once per episode on a grid of ``CELLS_PER_WAVELENGTH`` cells
per wavelength over the panel, and read at the nearest grid point: a lookup per wheel and control
period instead of a sum of cosines.
"""

from __future__ import annotations

import math

import numpy as np

#: plane waves in the sum [-]
MODES = 8
#: grid cells per wavelength of the field [-]
CELLS_PER_WAVELENGTH = 10
#: floor of the multiplier: friction never vanishes [-]
MIN_SCALE = 0.05


class FrictionField:
    """The multiplier of mu over ``panel`` ``(x0, y0, x1, y1)`` [m]; beyond it, the edge value.

    Args:
        variation: relative standard deviation of mu [-].
        wavelength: the waves' wavelength [m].
        panel: the bounds it is tabulated over [m].
        rng: the episode's generator (2 * ``MODES`` uniform draws).
    """

    def __init__(self, variation: float, wavelength: float,
                 panel: tuple[float, float, float, float], rng: np.random.Generator) -> None:
        angles = rng.uniform(0.0, 2.0 * math.pi, MODES)
        phases = rng.uniform(0.0, 2.0 * math.pi, MODES)
        self.variation, self.wavelength = variation, wavelength
        self.directions = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # unit vectors
        self.phases = phases  # [rad]
        x0, y0, x1, y1 = panel
        self.cell = wavelength / CELLS_PER_WAVELENGTH  # [m]
        self.x0, self.y0 = x0, y0
        self.nx = int(math.ceil((x1 - x0) / self.cell)) + 1
        self.ny = int(math.ceil((y1 - y0) / self.cell)) + 1
        xs = x0 + self.cell * np.arange(self.nx)
        ys = y0 + self.cell * np.arange(self.ny)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        table = np.maximum(MIN_SCALE, 1.0 + variation * self.unit_field(gx, gy))
        self._table = table.ravel().tolist()  # row-major: index ix * ny + iy
        self._inv = 1.0 / self.cell
        #: what ``at`` reads, for callers that inline it: (1 / cell, x0, y0, nx, ny, table)
        self.lookup = (self._inv, self.x0, self.y0, self.nx, self.ny, self._table)

    def unit_field(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """``f(x, y)``, the unit-variance field (exact, not tabulated) at points [m]."""
        k = 2.0 * math.pi / self.wavelength
        x = np.asarray(x, dtype=float)[..., None]
        y = np.asarray(y, dtype=float)[..., None]
        arg = k * (x * self.directions[:, 0] + y * self.directions[:, 1]) + self.phases
        return math.sqrt(2.0 / MODES) * np.cos(arg).sum(axis=-1)

    def at(self, x: float, y: float) -> float:
        """The multiplier [-] at the grid point nearest ``(x, y)`` [m]."""
        ix = int((x - self.x0) * self._inv + 0.5)
        iy = int((y - self.y0) * self._inv + 0.5)
        ix = 0 if ix < 0 else (self.nx - 1 if ix >= self.nx else ix)
        iy = 0 if iy < 0 else (self.ny - 1 if iy >= self.ny else iy)
        return self._table[ix * self.ny + iy]
