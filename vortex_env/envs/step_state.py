"""What a control step hands to its bookkeeping, and what an episode keeps constant.

:class:`StepState` holds one step's (or the reset's) true robot state, p_ref, errors and inputs:
what the termination checks, the reward and the ``info`` dict share. :class:`EpisodeConstants`
holds what ``reset`` fixes for the episode (the speed guard, the sensors' frame, the reward's
weights, the termination limits). SI units throughout.
"""

from __future__ import annotations

from typing import NamedTuple

from vortex_env.config import TaskConfig, TetherConfig


class StepState:
    """One step's true state and errors (a fresh object each step; ``reason`` set last).

    Args:
        state: the robot's true ``(x [m], y [m], yaw [rad], vx [m/s], vy [m/s], yaw rate
            [rad/s])`` (``Robot.state``).
        ref_x, ref_y: p_ref [m].
        tracking_error: distance from the robot to p_ref [m].
        heading_error: true e_delta towards p_ref, after the direction filter [rad].
        cross_track_error: distance to the reference polyline near p_ref, >= 0 [m].
        twist: net yaw since the reset [rad].
        steps: control steps since the reset [-].
        f_va_measured: the measured adhesion force F_VA [N].
        f_ref: the adhesion reference F_ref [N].
        throttle: the EDF throttle applied [0-1].
        scan: whether p_ref is on a scan segment.
        coverage_gain: fraction of the area covered this step [-].
        progress_gain: fraction of the trajectory p_ref advanced this step [-].
        action: this step's clipped action, float32 values as floats [-].
        prev_action: the previous step's [-].
        reason: the termination reason, or None (set once the checks have run).
        alignment_error: |p_ref's segment heading - yaw| after the direction filter, in
            [0, pi/2] [rad].
    """

    __slots__ = ("state", "ref_x", "ref_y", "tracking_error", "heading_error",
                 "cross_track_error", "twist", "steps", "f_va_measured", "f_ref", "throttle",
                 "scan", "alignment_error", "coverage_gain", "progress_gain", "action",
                 "prev_action", "reason")

    def __init__(self, state: tuple[float, float, float, float, float, float], ref_x: float,
                 ref_y: float, tracking_error: float, heading_error: float,
                 cross_track_error: float, twist: float, steps: int, f_va_measured: float,
                 f_ref: float, throttle: float, scan: bool = False, coverage_gain: float = 0.0,
                 progress_gain: float = 0.0, action: list[float] | tuple = (),
                 prev_action: list[float] | tuple = (), reason: str | None = None,
                 alignment_error: float = 0.0) -> None:
        self.state = state
        self.ref_x = ref_x
        self.ref_y = ref_y
        self.tracking_error = tracking_error
        self.heading_error = heading_error
        self.cross_track_error = cross_track_error
        self.twist = twist
        self.steps = steps
        self.f_va_measured = f_va_measured
        self.f_ref = f_ref
        self.throttle = throttle
        self.scan = scan
        self.alignment_error = alignment_error
        self.coverage_gain = coverage_gain
        self.progress_gain = progress_gain
        self.action = action
        self.prev_action = prev_action
        self.reason = reason


class EpisodeConstants(NamedTuple):
    """What the step needs that ``reset`` fixes for the episode."""

    agent_throttle: bool  # the action's third entry is the throttle (adhesion="agent")
    alpha: float  # the panel's inclination, for the sensors [rad]
    gravity: float  # |g| of the episode's physics [m/s^2]
    control_dt: float  # the control period [s]
    f_ref_model: tuple[float, float, float, float]  # the robot's own F_ref model: nominal
    # mass [kg], static friction [-], gravity [m/s^2] and the compensation factor k_comp [-]
    speed_limit: float  # speed beyond which the state counts as numerically broken [m/s]
    hold_steps: int  # the spin-up's control steps, beyond the time limit's max_steps [-]
    power_exponent: float  # the EDF's electrical power ~ throttle**this (EDF.power) [-]
    has_tether: bool  # a tether is simulated (its load cell reads a pull)
    progress_den: int  # trajectory points from the first to the last (at least 1) [-]
    reward_weights: tuple[float, ...]  # the reward's weights, in the order of reward.TERMS
    panel: tuple[float, float, float, float]  # the panel (x0, y0, x1, y1) [m]
    tether_cfg: TetherConfig  # the episode's tether limits (overstretch [m], twist [rad])
    task_cfg: TaskConfig  # the task's limits (lost_distance, finish_radius [m])
