"""A discrete PID block with output limits, conditional-integration anti-windup and a filtered
derivative."""

from __future__ import annotations

import math


class PID:
    """``u = kp e + ki ∫e dt + kd d(e)/dt``, the derivative through a first-order filter.

    Args:
        kp, ki, kd: gains (units: output per error, per error-second, per error/second).
        dt: sample period [s].
        u_min, u_max: output saturation.
        d_tau: derivative filter time constant [s] (0: raw difference).
        i_limit: bound on the integral term's contribution to the output (|ki ∫e| <= i_limit).

    Anti-windup: the integrator does not accumulate while the output is saturated in the direction
    the error pushes it (conditional integration), and its contribution is clamped to ``i_limit``.
    """

    def __init__(self, kp: float, ki: float = 0.0, kd: float = 0.0, *, dt: float,
                 u_min: float = -math.inf, u_max: float = math.inf, d_tau: float = 0.0,
                 i_limit: float = math.inf) -> None:
        if dt <= 0:
            raise ValueError(f"dt={dt!r} must be > 0 [s]")
        if u_min >= u_max:
            raise ValueError(f"u_min={u_min!r} must be below u_max={u_max!r}")
        self.kp, self.ki, self.kd = kp, ki, kd
        self.dt, self.u_min, self.u_max = dt, u_min, u_max
        self.i_limit = i_limit
        self._d_alpha = dt / (d_tau + dt)
        self.reset()

    def reset(self, integral: float = 0.0) -> None:
        """Clear the state; ``integral`` presets the integral term's output contribution."""
        self.i_term = integral
        self.d_term = 0.0
        self._e_prev: float | None = None

    def __call__(self, error: float, d_error: float | None = None) -> float:
        """One sample: return the saturated output. ``d_error`` overrides the differenced rate."""
        if d_error is None:
            d_error = 0.0 if self._e_prev is None else (error - self._e_prev) / self.dt
        self._e_prev = error
        self.d_term += self._d_alpha * (self.kd * d_error - self.d_term)
        p = self.kp * error
        u_unsat = p + self.i_term + self.d_term
        pushing_up = error * self.ki > 0
        saturated = ((u_unsat >= self.u_max and pushing_up)
                     or (u_unsat <= self.u_min and not pushing_up))
        if not saturated:
            self.i_term += self.ki * error * self.dt
            self.i_term = max(-self.i_limit, min(self.i_limit, self.i_term))
        u = p + self.i_term + self.d_term
        return max(self.u_min, min(self.u_max, u))
