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
        if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt={dt!r} must be a finite number > 0 [s]")
        for name, value in (("kp", kp), ("ki", ki), ("kd", kd), ("d_tau", d_tau)):
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}={value!r} must be a finite number >= 0")
        if not (isinstance(i_limit, int | float) and i_limit >= 0):
            raise ValueError(f"i_limit={i_limit!r} must be >= 0 (math.inf: no limit)")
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
            e_prev = self._e_prev
            d_error = 0.0 if e_prev is None else (error - e_prev) / self.dt
        self._e_prev = error
        d_term = self.d_term
        d_term += self._d_alpha * (self.kd * d_error - d_term)
        self.d_term = d_term
        ki = self.ki
        u_max, u_min = self.u_max, self.u_min
        p = self.kp * error
        i_term = self.i_term
        u_unsat = p + i_term + d_term
        pushing_up = error * ki > 0
        saturated = ((u_unsat >= u_max and pushing_up)
                     or (u_unsat <= u_min and not pushing_up))
        if not saturated:
            i_term += ki * error * self.dt
            # clamp to [-i_limit, i_limit]: = max(-lim, min(lim, i_term)), NaN included
            lim = self.i_limit
            if not i_term < lim:
                i_term = lim
            if not i_term > -lim:
                i_term = -lim
            self.i_term = i_term
        u = p + i_term + d_term
        # = max(u_min, min(u_max, u)) (the same result, NaN included), without the builtins
        if not u < u_max:
            u = u_max
        return u if u > u_min else u_min
