"""Gains and switches of the paper's cascaded PI-PID tracking controller (SPEC §6).

``ControllerConfig()`` is the controller this project ships: the paper's loop plus the named
additions, each a switch, that the paper's rules need in simulation. ``ControllerConfig.paper()``
is the paper's loop taken literally (every addition off), for the reproduction table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from vortex_env.config import check_choice, check_range, replace

DIRECTION_MODES = ("paper", "hysteresis", "segment", "forward_only")


@dataclass(frozen=True)
class LoopGains:
    """Gains of the heading PID and velocity PI for one surface class."""

    heading_kp: float = 1.0  # heading PID: wheel-speed difference (fraction) per rad [1/rad]
    heading_ki: float = 0.0  # [1/(rad s)]
    heading_kd: float = 0.0  # [s/rad]
    velocity_kp: float = 2.0  # velocity PI: wheel command (fraction) per m/s of error [s/m]
    velocity_ki: float = 10.0  # [1/m]
    lag_set: float = 0.02  # along-track distance to p_ref kept as a bearing lever [m]
    los_distance: float = 0.06  # line-of-sight guidance beyond this distance to p_ref [m]
    los_lookahead: float = 0.05  # line-of-sight look-ahead distance along the segment [m]
    los_ki: float = 0.0  # integral line-of-sight: cross-track integral gain [1/s]; 0: plain LOS

    def __post_init__(self) -> None:
        for f in fields(self):
            check_range(f"gains.{f.name}", getattr(self, f.name), 0.0, 1e3)
        check_range("gains.los_lookahead", self.los_lookahead, 1e-3, 10.0)


@dataclass(frozen=True)
class ControllerConfig:
    """The tracking controller: Eq. 3-6 with PID/PI loops, plus switchable additions."""

    e_delta_c: float = 0.1  # Eq. 6 velocity gate: no forward command while |e_delta| > this [rad]
    heading_d_tau: float = 0.05  # heading derivative filter time constant [s]
    heading_limit: float = 0.6  # bound on the heading PID output (wheel-speed fraction) [-]
    floor_gains: LoopGains = field(default_factory=LoopGains)  # |cos alpha| high: floor, ceiling
    wall_gains: LoopGains = field(default_factory=LoopGains)  # inclined and vertical surfaces
    # --- the additions of SPEC §6, each switchable ----------------------------------------
    hold_radius: float = 0.015  # within this of p_ref, aim along the path segment [m]; 0: off
    los_guidance: bool = True  # steer onto the segment's line when far from p_ref (gains.los_*)
    speed_filter_tau: float = 0.1  # low-pass on the differenced speed [s]; 0: off
    reset_integrator_at_pause: bool = True  # zero speed and a cleared velocity integral in pauses
    direction_mode: str = "segment"  # "paper" (Eq. 5), "hysteresis", "segment", "forward_only"
    direction_hysteresis: float = 0.35  # switch band around pi/2 in "hysteresis" mode [rad]
    velocity_feedforward: bool = True  # add v_ref / v_max to the velocity PI's output
    lag_gain: float = 1.0  # along-track: extra speed per m of lag past lag_set [1/s]; 0: off
    catchup_speed_max: float = 0.15  # cap on the lag-corrected speed target [m/s]
    lag_lead: float = 0.0  # the lag control acts on the lag predicted this far ahead [s]
    los_integral_lags: float = 3.0  # the LOS cross-track integral (gains.los_ki) runs only
    # within this many lag_set of p_ref: not in a catch-up after a turn, which would wind it up [-]
    los_integral_band: float = 0.001  # ... and only within this of the line: a standing offset,
    # not the approach from a start pose or a corner [m]
    heading_rate_from_gyro: bool = True  # heading D term from -yaw rate (gyro), not d(e)/dt
    gain_scheduling: bool = True  # wall gains where |cos alpha| < schedule_cos, else floor gains
    schedule_cos: float = 0.8  # |cos alpha| below which the wall gains apply [-]
    schedule_band: float = 0.02  # hysteresis of that switch, in |cos alpha| (~1.4 deg at 37) [-]

    def __post_init__(self) -> None:
        check_range("e_delta_c", self.e_delta_c, 0.0, math.pi, lo_open=True)
        check_range("heading_d_tau", self.heading_d_tau, 0.0, 10.0)
        check_range("heading_limit", self.heading_limit, 0.0, 1.0, lo_open=True)
        check_range("hold_radius", self.hold_radius, 0.0, 1.0)
        check_range("speed_filter_tau", self.speed_filter_tau, 0.0, 10.0)
        check_choice("direction_mode", self.direction_mode, DIRECTION_MODES)
        check_range("direction_hysteresis", self.direction_hysteresis, 0.0, math.pi / 2)
        check_range("lag_gain", self.lag_gain, 0.0, 100.0)
        check_range("catchup_speed_max", self.catchup_speed_max, 0.0, 10.0, lo_open=True)
        check_range("lag_lead", self.lag_lead, 0.0, 10.0)
        check_range("los_integral_lags", self.los_integral_lags, 0.0, 100.0)
        check_range("los_integral_band", self.los_integral_band, 0.0, 1.0)
        check_range("schedule_cos", self.schedule_cos, 0.0, 1.0)
        check_range("schedule_band", self.schedule_band, 0.0, 0.5)
        for name in ("floor_gains", "wall_gains"):
            if not isinstance(getattr(self, name), LoopGains):
                raise ValueError(f"{name}={getattr(self, name)!r} must be a LoopGains")
        for name in ("los_guidance", "reset_integrator_at_pause", "velocity_feedforward",
                     "heading_rate_from_gyro", "gain_scheduling"):
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name}={value!r} must be True or False")
            object.__setattr__(self, name, bool(value))  # numpy's bool stored as Python's

    @classmethod
    def paper(cls, **changes) -> ControllerConfig:
        """The paper's loop taken literally: every addition switched off."""
        base = cls(hold_radius=0.0, los_guidance=False, speed_filter_tau=0.0,
                   reset_integrator_at_pause=False,
                   direction_mode="paper", velocity_feedforward=False, lag_gain=0.0,
                   heading_rate_from_gyro=False,
                   gain_scheduling=False)
        return replace(base, **changes) if changes else base
