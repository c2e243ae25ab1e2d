"""A seeded, smooth random field of the wheel-surface friction over a panel (``ContactConfig``).

``mu(x, y) = mu_nominal * (1 + variation * f(x, y))``: ``f`` is a sum of ``MODES`` plane waves of
one wavelength, random directions and phases, scaled to unit variance (each wave of random phase
has variance 1/2). It is read at the nearest point of a grid of ``CELLS_PER_WAVELENGTH`` cells per
wavelength, each point computed when a wheel first comes near it and kept: a lookup per wheel
and control period, and no cost at reset however large the panel.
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
    """The multiplier of mu on a surface, its grid anchored at the panel's corner.

    Args:
        variation: relative standard deviation of mu [-].
        wavelength: the waves' wavelength [m].
        panel: ``(x0, y0, x1, y1)`` [m]; the grid's origin is ``(x0, y0)`` (the field extends
            beyond the panel).
        rng: the episode's generator (2 * ``MODES`` uniform draws).
    """

    def __init__(self, variation: float, wavelength: float,
                 panel: tuple[float, float, float, float], rng: np.random.Generator) -> None:
        angles = rng.uniform(0.0, 2.0 * math.pi, MODES)
        phases = rng.uniform(0.0, 2.0 * math.pi, MODES)
        self.variation, self.wavelength = variation, wavelength
        self.directions = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # unit vectors
        self.phases = phases  # [rad]
        self.x0, self.y0 = float(panel[0]), float(panel[1])
        self.cell = wavelength / CELLS_PER_WAVELENGTH  # [m]
        self._inv = 1.0 / self.cell
        k = 2.0 * math.pi / wavelength
        # the waves' wave vectors and phases as Python floats, for the point-by-point sum
        self._waves = tuple((k * float(c), k * float(s), float(p))
                            for (c, s), p in zip(self.directions, phases))
        self._norm = math.sqrt(2.0 / MODES)
        self._cache: dict[tuple[int, int], float] = {}

    def unit_field(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """``f(x, y)``, the unit-variance field (exact, not on the grid) at points [m]."""
        k = 2.0 * math.pi / self.wavelength
        x = np.asarray(x, dtype=float)[..., None]
        y = np.asarray(y, dtype=float)[..., None]
        arg = k * (x * self.directions[:, 0] + y * self.directions[:, 1]) + self.phases
        return math.sqrt(2.0 / MODES) * np.cos(arg).sum(axis=-1)

    def at(self, x: float, y: float) -> float:
        """The multiplier [-] at the grid point nearest ``(x, y)`` [m]."""
        ix = math.floor((x - self.x0) * self._inv + 0.5)
        iy = math.floor((y - self.y0) * self._inv + 0.5)
        key = (ix, iy)
        value = self._cache.get(key)
        if value is None:
            gx, gy = self.x0 + ix * self.cell, self.y0 + iy * self.cell
            f = 0.0
            for kx, ky, phase in self._waves:
                f += math.cos(kx * gx + ky * gy + phase)
            value = 1.0 + self.variation * self._norm * f
            value = value if value > MIN_SCALE else MIN_SCALE
            self._cache[key] = value
        return value
