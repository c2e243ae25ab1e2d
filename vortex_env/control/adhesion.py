"""The onboard adhesion loop of SPEC §2: F_ref from the measured inclination, PI on e_F to throttle.

One implementation, used by the env (``adhesion="auto"``) and by ``baselines.PIDPolicy`` when the
agent owns the throttle (``adhesion="agent"``).
"""

from __future__ import annotations

from vortex_env.config import AdhesionControlConfig, EDFConfig
from vortex_env.control.pid import PID
from vortex_env.physics.adhesion import steady_throttle


class AdhesionController:
    """PI on ``e_F = F_VA - F_ref`` (G2-calibrated load-cell force) to throttle ``T`` in [0, 1].

    With ``cfg.feedforward`` the steady-state throttle of F_ref (the inverse of the EDF curve of
    ``edf``) is added to the PI output, so the loop only trims model error and disturbances.

    Args:
        cfg: the PI gains and the feed-forward switch.
        edf: the fan's parameters (its steady-state curve, for the feed-forward).
        dt: the control period: the PI's sample period [s].
    """

    def __init__(self, cfg: AdhesionControlConfig, edf: EDFConfig, dt: float) -> None:
        self.cfg, self.edf = cfg, edf
        self.pi = PID(cfg.kp, cfg.ki, 0.0, dt=dt, u_min=-1.0, u_max=1.0)
        # steady_throttle's constants for the per-step call (the configs are frozen)
        self._feedforward = bool(cfg.feedforward)
        self._f_max = edf.f_max  # [N]
        self._inv_exponent = 1.0 / edf.exponent  # [-]

    def feedforward(self, f_ref: float) -> float:
        """Steady-state throttle [0-1] for ``f_ref`` [N]."""
        if not self.cfg.feedforward:
            return 0.0
        return steady_throttle(f_ref, self.edf)

    def reset(self, f_ref: float = 0.0, throttle: float | None = None) -> None:
        """Start in steady state: the integrator holds what ``throttle`` needs beyond feed-forward.

        ``throttle`` is the throttle that holds ``f_ref`` on the real fan (the env knows it when it
        spins the fan up at reset); ``None`` means the nominal curve's.
        """
        if throttle is None:
            throttle = steady_throttle(f_ref, self.edf)
        self.pi.reset(throttle - self.feedforward(f_ref))

    def __call__(self, f_va_measured: float, f_ref: float) -> float:
        """Throttle command [0-1] from the measured adhesion force and the reference [N]."""
        if self._feedforward:
            # = self.feedforward(f_ref) = steady_throttle(f_ref, edf), inlined: the same
            # operations; min(1, max(0, x)) written out (the same result, NaN included)
            x = f_ref / self._f_max
            x = x if x > 0.0 else 0.0
            ff = (x if x < 1.0 else 1.0) ** self._inv_exponent
        else:
            ff = 0.0
        pi = self.pi
        pi.u_min, pi.u_max = -ff, 1.0 - ff
        # e_F = F_VA - F_ref: too much force -> less throttle, hence the minus sign.
        return ff + pi(-(f_va_measured - f_ref))
