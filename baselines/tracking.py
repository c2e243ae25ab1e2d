"""The paper's cascaded PI-PID controller (Section IV-B, Fig. 4) acting from the observation alone.

:class:`TrackingController` is a function of (observation, its own state): usable standalone,
by :class:`PIDPolicy`, and by the residual policy. No pymunk, no gymnasium.

One step, with the observation's body-frame p_ref = (x, y):

1. Eq. 3-4: ``e_delta = atan2(y, x)`` (the bearing of p_ref minus the heading, in [-pi, pi]).
   *hold radius* (addition): closer than ``hold_radius`` to p_ref, the bearing is noise, so aim
   along the current path segment instead. *line-of-sight guidance* (addition): farther than
   ``los_distance`` from p_ref (it ran on while the robot turned at a corner), aim at the point
   ``los_lookahead`` ahead on the segment's line, so the robot rejoins the path instead of
   cutting the corner. On walls ``los_distance = 0``: the bearing of a point 2 cm away turns a
   few mm of down-slope slip into tenths of a radian, and every radian of skid-steer yaw costs
   more slip (SPEC §6); a long look-ahead keeps the corrections small.
2. Eq. 5 direction filter: ``|e_delta| > pi/2`` drives backwards: velocity command negated,
   heading feedback shifted by pi. Additions: *hysteresis* switches only past
   ``pi/2 +- direction_hysteresis``; *segment* (the default) decides from the direction of the
   current path segment instead of the bearing of p_ref, with the same band, so the sawtooth's
   returns run backwards and the pulse's 90 deg corners never reverse; *forward_only*.
3. Eq. 6 velocity gate: no velocity command while ``|e_delta| > e_delta_c`` (turn first); the
   velocity PI is frozen meanwhile, so it does not wind up.
4. Heading PID on ``e_delta`` -> wheel-speed difference; velocity PI on ``e_v = v_ref - v`` ->
   common wheel speed; the common speed is limited so that the differential is never clipped.
   *speed filter*, *integrator reset at pauses*, *velocity feed-forward*,
   *along-track lag control* and *gain scheduling on the measured inclination* are additions.
5. With ``adhesion="agent"``: the adhesion PI of SPEC §2 (``vortex_env.control``, the same code
   as the env's onboard loop) sets the throttle.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from baselines.gains import ControllerConfig, LoopGains
from vortex_env.config import PhysicsConfig
from vortex_env.control import PID, AdhesionController
from vortex_env.envs import observation as O
from vortex_env.scenarios import ScenarioConfig

HALF_PI = 0.5 * math.pi


#: angle wrapped to [-pi, pi) [rad] (Eq. 4's range); the observation's own helper
wrap = O.wrap


def direction_filter(e_delta: float, backward: bool, mode: str, band: float) -> bool:
    """Eq. 5: whether to drive backwards, given the bearing error and the current direction."""
    mag = abs(e_delta)
    if mode == "forward_only":
        return False
    if mode == "paper":
        return mag > HALF_PI
    # "hysteresis" on the bearing, "segment" on the path segment's direction: both with a band
    if backward:
        return mag > HALF_PI - band
    return mag > HALF_PI + band


#: a step of the segment heading (body frame) larger than any yaw change in one control period
#: (0.3 rad in 20 ms is 15 rad/s) marks the next segment [rad]
NEW_SEGMENT_JUMP = 0.3


class TrackingController:
    """Heading PID + velocity PI (+ adhesion PI) for one robot."""

    def __init__(self, cfg: ControllerConfig, physics: PhysicsConfig, *,
                 adhesion_agent: bool = False) -> None:
        self.cfg = cfg
        self.dt = physics.sim.control_dt  # [s]
        self.v_max = physics.robot.max_wheel_speed  # [m/s]
        self.adhesion = (AdhesionController(physics.adhesion_control, physics.edf, self.dt)
                         if adhesion_agent else None)
        self._gains: LoopGains | None = None
        self.reset()

    def _make_loops(self, g: LoopGains) -> None:
        c = self.cfg
        self.heading = PID(g.heading_kp, g.heading_ki, g.heading_kd, dt=self.dt,
                           u_min=-c.heading_limit, u_max=c.heading_limit, d_tau=c.heading_d_tau)
        self.velocity = PID(g.velocity_kp, g.velocity_ki, 0.0, dt=self.dt, u_min=-1.0, u_max=1.0)
        self._gains = g

    def reset(self) -> None:
        """Clear every state (start of an episode)."""
        self._gains = None
        self.backward = False
        self.v_filtered = 0.0
        self.ct_integral = 0.0  # integral of the cross-track error on LOS guidance [m s]
        self.ct_segment: float | None = None  # last step's segment heading, body frame [rad]
        self.started = False
        if self.adhesion is not None:
            self.adhesion.reset()

    def gains_for(self, cos_alpha: float) -> LoopGains:
        """Gain schedule on the measured inclination (or the floor gains when it is off).

        The gains in use are kept until ``|cos alpha|`` is ``schedule_band`` past
        ``schedule_cos``: IMU noise near the threshold must not switch them every step (each
        switch rebuilds the loops, clearing their integrators).
        """
        c = self.cfg
        if not c.gain_scheduling:
            return c.floor_gains
        a = abs(cos_alpha)
        if self._gains is c.wall_gains and a < c.schedule_cos + c.schedule_band:
            return c.wall_gains
        if self._gains is c.floor_gains and a >= c.schedule_cos - c.schedule_band:
            return c.floor_gains
        return c.wall_gains if a < c.schedule_cos else c.floor_gains

    def _cross_track_integral(self, ct: float, seg: float, dist: float, pause: bool,
                              g: LoopGains) -> float:
        """The integral LOS's cross-track integral [m s] after this step: restarted on a new
        segment, integrated only near the line and p_ref and not in pauses, bounded at a 45 deg
        aim (``los_ki`` times it at most ``los_lookahead``). ``ct`` [m], ``seg`` the segment
        heading in the body frame [rad], ``dist`` the distance to p_ref [m]."""
        c = self.cfg
        if self.ct_segment is None or abs(wrap(seg - self.ct_segment)) > NEW_SEGMENT_JUMP:
            self.ct_integral = 0.0  # the last segment's integral says nothing about this line
        self.ct_segment = seg
        if (not pause and dist < c.los_integral_lags * g.lag_set
                and abs(ct) < c.los_integral_band):
            bound = g.los_lookahead / g.los_ki
            self.ct_integral = max(-bound, min(bound, self.ct_integral + ct * self.dt))
        return self.ct_integral

    def __call__(self, obs: np.ndarray) -> tuple[float, float, float | None]:
        """Left, right wheel commands in [-1, 1] and the throttle in [0, 1] (None: env's own)."""
        c = self.cfg
        g = self.gains_for(float(obs[O.COS_ALPHA]))
        if g is not self._gains:
            self._make_loops(g)
        if self.adhesion is not None and not self.started:
            self.adhesion.reset(float(obs[O.FORCE_REF]), float(obs[O.THROTTLE]))
        self.started = True
        x, y = float(obs[0]), float(obs[1])
        pause = obs[O.IS_PAUSE] > 0.5
        v_ref = float(obs[O.V_REF])
        # Eq. 3-4, with the hold radius
        dist = math.hypot(x, y)
        if c.hold_radius > 0.0 and dist < c.hold_radius:
            e = float(obs[O.SEGMENT_HEADING])
        elif c.los_guidance and dist > g.los_distance:
            # line-of-sight guidance: steer onto the segment's line (a point los_lookahead ahead
            # on it) instead of cutting straight across to p_ref; with los_ki, integral LOS
            ct = float(obs[O.CROSS_TRACK])
            seg = float(obs[O.SEGMENT_HEADING])
            aim = ct
            if g.los_ki > 0.0:
                aim += g.los_ki * self._cross_track_integral(ct, seg, dist, pause, g)
            e = wrap(seg + math.atan2(-aim, g.los_lookahead))
        else:
            e = math.atan2(y, x)
        # Eq. 5: from the bearing (paper), or from the path segment's direction (addition)
        e_dir = float(obs[O.SEGMENT_HEADING]) if c.direction_mode == "segment" else e
        self.backward = direction_filter(e_dir, self.backward, c.direction_mode,
                                         c.direction_hysteresis)
        sign = -1.0 if self.backward else 1.0
        if self.backward:
            e = wrap(e - math.pi)
        behind = c.direction_mode == "segment" and abs(e) > HALF_PI
        if behind:
            # p_ref lies against the chosen direction of travel (it has not passed the robot yet
            # after a reversal): aim along the segment and wait instead of spinning round
            e_seg = float(obs[O.SEGMENT_HEADING])
            e = wrap(e_seg - math.pi) if self.backward else e_seg
        # heading PID
        d_e = -float(obs[O.YAW_RATE]) if c.heading_rate_from_gyro else None
        u_w = self.heading(e, d_e)
        # speed measurement and the velocity PI
        v = float(obs[O.SPEED])
        if c.speed_filter_tau > 0.0:
            self.v_filtered += (v - self.v_filtered) * self.dt / (c.speed_filter_tau + self.dt)
            v = self.v_filtered
        v_dir = sign * v  # speed in the direction of travel [m/s]
        v_target = v_ref
        if c.lag_gain > 0.0 and v_ref > 0.0:
            along = sign * x  # distance of p_ref ahead along the direction of travel [m]
            # the lag predicted lag_lead ahead at the closing speed: brakes a catch-up in time
            along += c.lag_lead * (v_ref - v_dir)
            v_target = min(c.catchup_speed_max,
                           max(0.0, v_ref + c.lag_gain * (along - g.lag_set)))
        gated = abs(e) > c.e_delta_c
        if behind:
            v_target = 0.0
        if pause and c.reset_integrator_at_pause:
            # hold: a cleared integral; only creep up to the pause point until within hold_radius
            self.velocity.reset()
            along = sign * x
            u_v = (min(c.catchup_speed_max, c.lag_gain * along) / self.v_max
                   if along > c.hold_radius and not behind else 0.0)
        elif gated:
            u_v = 0.0  # Eq. 6; the velocity PI is not updated (no wind-up while turning)
        else:
            u_v = self.velocity(v_target - v_dir)
            if c.velocity_feedforward:
                u_v += v_target / self.v_max
        # wheel mixing with steering priority: the common speed gives way to the differential
        room = max(0.0, 1.0 - abs(u_w))
        u_v = max(-room, min(room, u_v))
        left, right = sign * u_v - u_w, sign * u_v + u_w
        throttle = None
        if self.adhesion is not None:
            throttle = self.adhesion(float(obs[O.FORCE]), float(obs[O.FORCE_REF]))
        return left, right, throttle


class PIDPolicy:
    """The reference controller with a stable-baselines3 model's ``predict`` interface.

    Like a recurrent SB3 model it keeps state between calls: each robot's loops (integrators,
    direction filter, gain schedule), one per row of a batch. Pass ``episode_start`` (as SB3's
    ``evaluate_policy`` does) or call ``reset()`` when an episode starts.

    Args:
        env: the env (possibly wrapped or vectorised), its ``PhysicsConfig``, or a
            ``ScenarioConfig`` (default physics); it gives the time step, the maximum wheel
            speed and whether the agent owns the throttle.
        config: the controller's gains and switches (default: the tuned, shipped ones).
        adhesion_agent: override whether the action has a throttle entry (default: from env).
    """

    def __init__(self, env: Any = None, config: ControllerConfig | None = None, *,
                 adhesion_agent: bool | None = None) -> None:
        physics, agent = physics_of(env)
        self.physics = physics
        if adhesion_agent is not None and not isinstance(adhesion_agent, (bool, np.bool_)):
            raise ValueError(f"adhesion_agent={adhesion_agent!r} must be True, False or None")
        adhesion_agent = None if adhesion_agent is None else bool(adhesion_agent)
        self.adhesion_agent = agent if adhesion_agent is None else adhesion_agent
        if config is None:
            from baselines.tuned import TUNED

            config = TUNED
        if not isinstance(config, ControllerConfig):
            raise ValueError(f"config={config!r} must be a baselines.ControllerConfig (or None: "
                             "the tuned gains)")
        self.config = config
        self._controllers: list[TrackingController] = []

    def reset(self) -> None:
        """Forget every robot's controller state."""
        self._controllers = []

    def _controller(self, i: int) -> TrackingController:
        while len(self._controllers) <= i:
            self._controllers.append(TrackingController(self.config, self.physics,
                                                        adhesion_agent=self.adhesion_agent))
        return self._controllers[i]

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """Actions for one observation ``(28,)`` or a batch ``(n, 28)``; ``state`` is passed on."""
        obs = as_observations(observation)
        single = obs.ndim == 1
        batch = obs[None] if single else obs
        n_act = 3 if self.adhesion_agent else 2
        actions = np.zeros((len(batch), n_act), dtype=np.float32)
        starts = None
        if episode_start is not None:
            starts = np.atleast_1d(np.asarray(episode_start, dtype=bool))
            if starts.shape not in ((1,), (len(batch),)):
                raise ValueError(f"episode_start of shape {starts.shape}; expected () or "
                                 f"({len(batch)},) for {len(batch)} observation(s)")
            starts = np.broadcast_to(starts, (len(batch),))
        for i, ob in enumerate(batch):
            ctrl = self._controller(i)
            if starts is not None and starts[i]:
                ctrl.reset()
            left, right, throttle = ctrl(ob)
            actions[i, 0], actions[i, 1] = left, right
            if n_act == 3:
                actions[i, 2] = 2.0 * (throttle if throttle is not None else 0.0) - 1.0
        return (actions[0] if single else actions), state


def as_observations(observation: Any) -> np.ndarray:
    """``observation`` as float64, checked to be one vortex_env observation or a batch of them."""
    try:
        obs = np.asarray(observation, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"observation {observation!r:.60} is not an array of numbers") from exc
    if obs.ndim not in (1, 2) or obs.shape[-1] != O.SIZE:
        raise ValueError(f"observation of shape {obs.shape}; expected ({O.SIZE},) or "
                         f"(n, {O.SIZE}) (vortex_env's observation)")
    if not np.isfinite(obs).all():  # before any loop sees it: a NaN would stay in the integrators
        bad = np.flatnonzero(~np.isfinite(obs.reshape(-1, O.SIZE)).all(axis=0)).tolist()
        raise ValueError(f"observation has non-finite entries (indices {bad}); the controller's "
                         "state is unchanged")
    return obs


def physics_of(env: Any) -> tuple[PhysicsConfig, bool]:
    """The physics config and adhesion mode of an env, wrapped env, vector env or config."""
    if env is None:
        return PhysicsConfig(), False
    if isinstance(env, PhysicsConfig):
        return env, False
    if isinstance(env, ScenarioConfig):  # the default physics, the scenario's adhesion mode
        return PhysicsConfig(), env.adhesion == "agent"
    for getter in (lambda e: e.unwrapped, lambda e: e.envs[0].unwrapped):
        try:
            base = getter(env)
            return base.physics_cfg, base.scenario.adhesion == "agent"
        except AttributeError:
            continue
    try:  # a vector env whose sub-envs live in other processes
        cfg = env.get_attr("physics_cfg")[0]
        sc = env.get_attr("scenario")[0]
        return cfg, sc.adhesion == "agent"
    except AttributeError:
        pass
    raise ValueError(f"PIDPolicy(env): cannot find the physics config of {type(env).__name__}; "
                     "give a vortex_env env (wrapped or vectorised), a PhysicsConfig or a "
                     "ScenarioConfig")
