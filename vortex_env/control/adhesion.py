"""The onboard adhesion loop of SPEC §2: F_ref from the measured inclination, PI on e_F to throttle.

One implementation, used by the env (``adhesion="auto"``) and by ``baselines.PIDPolicy`` when the
agent owns the throttle (``adhesion="agent"``).
"""

from __future__ import annotations

from vortex_env.config import AdhesionControlConfig, EDFConfig
from vortex_env.control.pid import PID


class AdhesionController:
    """PI on ``e_F = F_VA - F_ref`` (G2-calibrated load-cell force) to throttle ``T`` in [0, 1].

    With ``cfg.feedforward`` the steady-state throttle of F_ref (the inverse of the EDF curve of
    ``edf``) is added to the PI output, so the loop only trims model error and disturbances.
    """

    def __init__(self, cfg: AdhesionControlConfig, edf: EDFConfig, dt: float) -> None:
        self.cfg, self.edf = cfg, edf
        self.pi = PID(cfg.kp, cfg.ki, 0.0, dt=dt, u_min=-1.0, u_max=1.0)

    def feedforward(self, f_ref: float) -> float:
        """Steady-state throttle [0-1] for ``f_ref`` [N]."""
        if not self.cfg.feedforward:
            return 0.0
        return min(1.0, max(0.0, f_ref / self.edf.f_max)) ** (1.0 / self.edf.exponent)

    def reset(self, f_ref: float | None = None) -> None:
        """Clear the integrator; without feed-forward, preset it to the throttle of ``f_ref``."""
        preset = 0.0
        if f_ref is not None and not self.cfg.feedforward:
            preset = min(1.0, max(0.0, f_ref / self.edf.f_max)) ** (1.0 / self.edf.exponent)
        self.pi.reset(preset)

    def __call__(self, f_va_measured: float, f_ref: float) -> float:
        """Throttle command [0-1] from the measured adhesion force and the reference [N]."""
        ff = self.feedforward(f_ref)
        self.pi.u_min, self.pi.u_max = -ff, 1.0 - ff
        # e_F = F_VA - F_ref: too much force -> less throttle, hence the minus sign.
        return ff + self.pi(-(f_va_measured - f_ref))
