"""The electric ducted fan and the onboard adhesion PI (SPEC §1-2).

Part of :mod:`vortex_env.config`; SI units, validated in ``__post_init__``.
"""

from __future__ import annotations

from dataclasses import dataclass

from vortex_env.validation import check_range


@dataclass(frozen=True)
class EDFConfig:
    """The electric ducted fan: throttle to adhesion force (SPEC §1), its ripple and start-up."""

    f_max: float = 70.0  # adhesion force at full throttle [N] (assumed; 64 % gives ~36 N)
    exponent: float = 1.5  # steady state F = f_max * T**exponent [-] (assumed)
    tau: float = 0.125  # first-order time constant of the force [s] (identified on Fig. 7's
    # first throttle peak: ``python -m train calibrate``)
    delay: float = 0.03  # transport delay from throttle to force [s] (assumed)
    power_max: float = 350.0  # electrical power at full throttle [W] (assumed, for energy_J)
    # momentum theory: the induced power of a fan making thrust F is ~ F**1.5, so the electrical
    # power is power_max (F / f_max)**power_exponent = power_max T**(exponent power_exponent)
    power_exponent: float = 1.5  # [-] (momentum theory)
    # thrust ripple: the force is multiplied by (1 + ripple r), r a unit-variance
    # Ornstein-Uhlenbeck process of correlation time ripple_tau (turbulence in the skirt gap)
    ripple: float = 0.005  # relative standard deviation of the thrust ripple [-] (assumed:
    # 0.18 N at 36 N)
    ripple_tau: float = 0.05  # correlation time of the ripple [s] (assumed)
    # start-up as in the paper's experiments: the fan starts at rest and the onboard adhesion
    # PI spins it up while the robot is held in place; the path starts when it is released
    spinup_hold: float = 1.5  # time the robot is held while the fan spins up [s] (assumed: the
    # PI settles in < 1 s); 0: start at the steady state of F_ref (spun up before the episode)

    def __post_init__(self) -> None:
        check_range("edf.f_max", self.f_max, 0, lo_open=True)
        check_range("edf.exponent", self.exponent, 0.1, 5)
        check_range("edf.tau", self.tau, 0, 10)
        check_range("edf.delay", self.delay, 0, 1)
        check_range("edf.power_max", self.power_max, 0)
        check_range("edf.power_exponent", self.power_exponent, 0.5, 3)
        check_range("edf.ripple", self.ripple, 0, 0.5)
        check_range("edf.ripple_tau", self.ripple_tau, 1e-3, 10)
        check_range("edf.spinup_hold", self.spinup_hold, 0, 30)


@dataclass(frozen=True)
class AdhesionControlConfig:
    """The onboard adhesion PI of SPEC §2 (e_F = F_VA - F_ref to throttle).

    The compensator gain K of F_ref = F_c (K + 1) is a scenario field (``ScenarioConfig.k_comp``,
    ``gymnasium.make(..., k_comp=...)``), since it is chosen per surface and tether.
    """

    kp: float = 0.004  # proportional gain [1/N] (assumed, tuned)
    ki: float = 0.08  # integral gain [1/(N s)] (assumed, tuned)
    # add the steady-state throttle of F_ref to the PI output (an addition to the paper's loop,
    # Fig. 4, which is a PI alone: the calibrated world uses the paper's loop)
    feedforward: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.feedforward, bool):
            raise ValueError(f"adhesion_control.feedforward={self.feedforward!r} must be true "
                             "or false")
        check_range("adhesion_control.kp", self.kp, 0, 1)
        check_range("adhesion_control.ki", self.ki, 0, 10)
