"""The Gymnasium environment: a tethered vortex robot following a coverage path on a panel."""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from vortex_env import paths
from vortex_env.config import (
    PhysicsConfig,
    RewardConfig,
    TaskConfig,
    TetherConfig,
    from_dict,
    unknown_key_error,
)
from vortex_env.control.adhesion import AdhesionController
from vortex_env.envs import observation as O
from vortex_env.envs.randomize import sample_physics
from vortex_env.envs.reward import reward_terms, weighted_sum
from vortex_env.envs.task import KIND_NAMES, PAUSE, SCAN, TRANSIT, CoverageTask
from vortex_env.physics.adhesion import critical_force, critical_force_imu, reference_force
from vortex_env.physics.sensors import Sensors
from vortex_env.physics.surface import Surface
from vortex_env.physics.tether import make_tether
from vortex_env.physics.world import World
from vortex_env.scenarios import RandomizationConfig, ScenarioConfig, resolve_scenario

#: reset options besides the scenario fields
RESET_OPTIONS = ("scenario",)
#: speed beyond which the state counts as numerically broken, times the max wheel speed [-]
ABSURD_SPEED_FACTOR = 10.0


class VortexClimbEnv(gym.Env):
    """A skid-steer vortex climbing robot following the paper's sawtooth or pulse coverage path.

    The robot (2.21 kg, four servo-driven wheels, an EDF pressing it on) drives in the plane of a
    flat panel of inclination ``alpha`` (0 deg floor, 90 deg wall, 180 deg ceiling); pymunk
    simulates it at ``physics_dt`` inside each control period ``T_s`` = 0.02 s. The reference point
    p_ref runs along the planned trajectory (``paths``); the task is to stay on it, aligned, and
    attached.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``, or ``(3,)`` with ``adhesion="agent"``. Out-of-range values are
    clipped; a wrong shape or a non-finite value is a ``ValueError``.

    | idx | action | unit |
    |-----|--------|------|
    | 0 | left wheel-speed command, fraction of the max wheel speed (0.18 m/s) | - |
    | 1 | right wheel-speed command, fraction of the max wheel speed | - |
    | 2 | (``adhesion="agent"`` only) throttle: [-1, 1] maps to [0, 1] | - |

    ## Observation Space

    ``Box`` of 26 float32 in the robot's body frame (x forward, y left), built from noisy sensors;
    see :mod:`vortex_env.envs.observation` for the index table (index, meaning, unit, range):
    p_ref and 3 look-ahead points, heading error, segment heading, cross-track error, speed, yaw
    rate, segment kind (scan/transit/pause), v_ref, measured F_VA, F_ref, throttle, cos(alpha),
    down-slope direction, tether pull, progress.

    ## Rewards

    The weighted sum of the named terms of :mod:`vortex_env.envs.reward` (tracking, heading,
    coverage, progress, effort, smoothness, energy, terminal, completion) with the weights of
    ``RewardConfig``; ``info["rewards"]`` holds the unweighted terms of the step.

    ## Starting State

    At the path's first waypoint, facing along the first segment, wheels at rest, the fan already
    at the steady state of F_ref (spun up while the robot was held). With ``randomize=True`` the
    physical parameters and the start pose are sampled (``RandomizationConfig``); the reset
    ``info["randomized"]`` reports the sampled values.

    ## Episode End

    Terminated with ``info["termination_reason"]``: ``"completed"`` (p_ref at the last point and
    the robot within ``finish_radius``), ``"detached"`` (normal force <= 0), ``"off_surface"``
    (beyond the panel), ``"lost_path"`` (tracking error > ``lost_distance``),
    ``"tether_overstretch"``, ``"tether_twist"`` (|net yaw| > ``twist_limit``), ``"numerical"``
    (non-finite or absurd state; a warning says what). Truncated at ``time_limit_factor`` (1.5)
    times the trajectory's duration.

    ## Arguments

    ``gymnasium.make("vortex_env:VortexSawtooth-v0", scenario=..., inclination_deg=...,
    area_yaw_deg=..., adhesion="auto"|"agent", tether="none"|"lumped"|"chain",
    reference="time"|"progress", randomize=False, noise=True, obstacles=(...),
    render_mode=None|"rgb_array"|"human")``. Any other ``ScenarioConfig`` field (``area_length``,
    ``zeta``, ``v_scan``, ...) may be given too; ``physics``, ``task``, ``reward`` and
    ``randomization`` take config objects or nested dicts. An unknown keyword is a ``ValueError``
    that names it. ``reset(options={"scenario": name, <field>: value})`` changes the scenario from
    that episode on.

    ## Version History

    * v0: initial release.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 50}

    def __init__(self, scenario: str | ScenarioConfig | None = None, *, path_kind: str = "sawtooth",
                 render_mode: str | None = None,
                 physics: PhysicsConfig | Mapping | None = None,
                 task: TaskConfig | Mapping | None = None,
                 reward: RewardConfig | Mapping | None = None,
                 randomization: RandomizationConfig | Mapping | None = None,
                 **overrides: Any) -> None:
        from vortex_env.scenarios import DEFAULT_SCENARIO

        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}; choose None or one of "
                             f"{self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.physics_cfg = _as(PhysicsConfig, physics)
        self.task_cfg = _as(TaskConfig, task)
        self.reward_cfg = _as(RewardConfig, reward)
        self.randomization_cfg = _as(RandomizationConfig, randomization)
        name = scenario if scenario is not None else DEFAULT_SCENARIO[path_kind]
        self.scenario = resolve_scenario(name, overrides)
        self._configure(self.scenario)
        n_act = 3 if self.scenario.adhesion == "agent" else 2
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), np.float32)
        lo, hi = O.bounds(self.task_cfg.obs_position_range)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float32)
        self._renderer = None
        self.world: World | None = None

    # ------------------------------------------------------------------ configuration
    def _configure(self, sc: ScenarioConfig) -> None:
        """Plan the path and trajectory of scenario ``sc``."""
        cfg = self.physics_cfg
        common = dict(origin=sc.area_origin, yaw_deg=sc.area_yaw_deg, p_offset=sc.p_offset,
                      obstacles=sc.obstacles, robot_length=cfg.robot.length,
                      inflate_radius=cfg.robot.half_diagonal)
        if sc.path == "sawtooth":
            self.path = paths.sawtooth(sc.area_length, sc.area_width, sc.zeta,
                                       s_offset=sc.s_offset, **common)
        else:
            self.path = paths.pulse(sc.area_length, sc.area_width, sc.zeta, **common)
        ts = cfg.sim.control_dt
        self.trajectory = self.path.trajectory(ts, v_scan=sc.v_scan, v_transit=sc.v_transit,
                                               pause=sc.pause)
        self.task = CoverageTask(self.path, self.trajectory, self.task_cfg, sc.reference, sc.zeta)
        self.max_steps = int(math.ceil(sc.time_limit_factor * self.task.n))
        wps = np.asarray(self.path.waypoints)
        lo, hi = wps.min(axis=0), wps.max(axis=0)
        m = self.task_cfg.panel_margin
        self.panel = (lo[0] - m, lo[1] - m, hi[0] + m, hi[1] + m)  # x0, y0, x1, y1 [m]
        tc = cfg.tether
        anchor = tc.anchor if tc.anchor is not None else (
            0.5 * (lo[0] + hi[0]), hi[1] + tc.anchor_margin)
        far = float(np.max(np.hypot(wps[:, 0] - anchor[0], wps[:, 1] - anchor[1])))
        self.tether_anchor = (float(anchor[0]), float(anchor[1]))  # [m]
        self.tether_length = tc.length if tc.length is not None else far + tc.slack  # [m]
        d0 = wps[1] - wps[0]
        self.start_pose = (float(wps[0, 0]), float(wps[0, 1]), math.atan2(d0[1], d0[0]))

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options:
            self._apply_options(options)
        sc = self.scenario
        rng = self.np_random
        cfg, randomized = self.physics_cfg, {}
        x0, y0, yaw0 = self.start_pose
        if sc.randomize:
            cfg, randomized = sample_physics(cfg, self.randomization_cfg, rng)
            r = self.randomization_cfg
            x0 += float(rng.uniform(-r.start_position, r.start_position))
            y0 += float(rng.uniform(-r.start_position, r.start_position))
            yaw0 += float(rng.uniform(-r.start_yaw, r.start_yaw))
        self.cfg = cfg
        surface = Surface(sc.alpha, cfg.sim.gravity)
        tether = make_tether(sc.tether, cfg.tether, anchor=self.tether_anchor,
                             length=self.tether_length)
        # a fresh world each episode: no solver warm-start or contact state leaks between episodes
        self.world = World(cfg, surface, obstacles=sc.obstacles, tether=tether)
        nominal = self.physics_cfg
        self._f_ref0 = reference_force(
            critical_force(nominal.robot.mass, nominal.robot.mu_static, sc.alpha,
                           nominal.sim.gravity), sc.k_comp)
        throttle0 = self.world.edf.throttle_for(self._f_ref0)
        self.world.reset((x0, y0), yaw0, throttle0)
        self.sensors = Sensors(cfg.sensors, cfg.robot, rng, enabled=sc.noise)
        self.adhesion = AdhesionController(nominal.adhesion_control, nominal.edf,
                                           cfg.sim.control_dt)
        self.adhesion.reset(self._f_ref0, throttle0)
        self.throttle = throttle0
        self.task.reset()
        self.yaw0 = yaw0
        self.steps = 0
        self.prev_action = np.zeros(self.action_space.shape, dtype=np.float32)
        self._reading = self._read()
        self._prev_xy = (self._reading.x, self._reading.y)
        self._speed_meas = 0.0
        self.f_ref = self._measured_f_ref()
        self._obs = self._observation()
        info = self._info(None, {}, 0.0)
        if sc.randomize:
            info["randomized"] = randomized
        return self._obs.copy(), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action has shape {a.shape}; expected {self.action_space.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action {a.tolist()} has a non-finite value")
        a = np.clip(a, -1.0, 1.0)
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        world, task, sc = self.world, self.task, self.scenario
        if sc.adhesion == "agent":
            self.throttle = 0.5 * (float(a[2]) + 1.0)
        else:
            self.throttle = self.adhesion(self._reading.f_va, self.f_ref)
        world.step(float(a[0]), float(a[1]), self.throttle)
        self.steps += 1
        reason = self._numerical_fault()
        if reason is None:
            pos = world.robot.position
            advanced = task.advance(pos)
            cov_gain = task.update_coverage(pos)
            self._reading = self._read()
            r = self._reading
            dt = self.cfg.sim.control_dt
            self._speed_meas = ((r.x - self._prev_xy[0]) * math.cos(r.yaw)
                                + (r.y - self._prev_xy[1]) * math.sin(r.yaw)) / dt
            self._prev_xy = (r.x, r.y)
            self.f_ref = self._measured_f_ref()
            self._obs = self._observation()
            reason = self._termination(pos)
        else:
            advanced, cov_gain = 0, 0.0
        terms = reward_terms(
            tracking_error=self._tracking_error(), heading_error=self._heading_error(),
            scan=bool(task.scan[task.idx]), coverage_gain=cov_gain,
            progress_gain=advanced / max(1, task.n - 1), action=a,
            prev_action=self.prev_action, throttle=world.edf.throttle,
            exponent=self.cfg.edf.exponent, termination_reason=reason, cfg=self.reward_cfg)
        self.prev_action = a.astype(np.float32)
        reward = weighted_sum(terms, self.reward_cfg)
        truncated = reason is None and self.steps >= self.max_steps
        info = self._info(reason, terms, reward)
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), float(reward), reason is not None, truncated, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode=None")
            return None
        if self._renderer is None:
            from vortex_env.envs.render import Renderer

            self._renderer = Renderer(self, self.render_mode)
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ internals
    def _apply_options(self, options: Mapping[str, Any]) -> None:
        options = dict(options)
        name = options.pop("scenario", self.scenario)
        valid = list(RESET_OPTIONS) + list(ScenarioConfig.__dataclass_fields__)
        for key in options:
            if key not in valid:
                raise unknown_key_error("reset option", key, valid)
        new = resolve_scenario(name, options)
        if new.adhesion != self.scenario.adhesion:
            raise ValueError(f"reset option adhesion={new.adhesion!r} would change the action "
                             f"space; make a new env instead (now {self.scenario.adhesion!r})")
        self.scenario = new
        self._configure(new)

    def _read(self):
        body = self.world.robot.body
        p = body.position
        return self.sensors.read(p.x, p.y, body.angle, body.angular_velocity,
                                 self.scenario.alpha, self.world.edf.force, self.cfg.sim.gravity)

    def _measured_f_ref(self) -> float:
        """F_ref from the IMU angles with the nominal mass and friction (the robot's own model)."""
        nom = self.physics_cfg
        fc = critical_force_imu(nom.robot.mass, nom.robot.mu_static, self._reading.phi,
                                self._reading.theta, nom.sim.gravity)
        return reference_force(fc, self.scenario.k_comp)

    def _observation(self) -> np.ndarray:
        r, task, world = self._reading, self.task, self.world
        c, s = math.cos(r.yaw), math.sin(r.yaw)
        obs = np.empty(O.SIZE, dtype=np.float64)
        rx, ry = task.reference()
        bx, by = O.to_body(rx - r.x, ry - r.y, c, s)
        obs[0], obs[1] = bx, by
        k = 2
        for off in self.task_cfg.lookahead_steps[: O.N_LOOKAHEAD]:
            lx, ly = task.reference(int(off))
            obs[k], obs[k + 1] = O.to_body(lx - r.x, ly - r.y, c, s)
            k += 2
        obs[O.HEADING_ERROR] = math.atan2(by, bx) if (bx or by) else 0.0
        obs[O.SEGMENT_HEADING] = O.wrap(task.segment_heading() - r.yaw)
        obs[O.CROSS_TRACK] = task.line_offset((r.x, r.y))
        obs[O.SPEED] = self._speed_meas
        obs[O.YAW_RATE] = r.yaw_rate
        kind = task.kind[task.idx]
        obs[O.IS_SCAN], obs[O.IS_TRANSIT] = float(kind == SCAN), float(kind == TRANSIT)
        obs[O.IS_PAUSE] = float(kind == PAUSE)
        obs[O.V_REF] = task.v_ref[task.idx]
        obs[O.FORCE], obs[O.FORCE_REF], obs[O.THROTTLE] = r.f_va, self.f_ref, self.throttle
        ca = math.cos(r.phi) * math.cos(r.theta)
        obs[O.COS_ALPHA] = ca
        # down-slope is -y in the surface frame; in the body frame (-sin yaw, -cos yaw) * sin(alpha)
        sa = math.sqrt(max(0.0, 1.0 - ca * ca))
        obs[O.DOWNSLOPE.start], obs[O.DOWNSLOPE.start + 1] = -s * sa, -c * sa
        px, py = world.tether.pull
        obs[O.TETHER.start], obs[O.TETHER.start + 1] = O.to_body(px, py, c, s)
        obs[O.PROGRESS] = task.idx / max(1, task.n - 1)
        lo, hi = self.observation_space.low, self.observation_space.high
        return np.clip(obs, lo, hi).astype(np.float32)

    def _tracking_error(self) -> float:
        return self.task.tracking_error(self.world.robot.position)

    def _heading_error(self) -> float:
        """True e_delta after the direction filter, in [-pi/2, pi/2] [rad]."""
        x, y = self.world.robot.position
        rx, ry = self.task.reference()
        if math.hypot(rx - x, ry - y) < 1e-9:
            return 0.0
        e = O.wrap(math.atan2(ry - y, rx - x) - self.world.robot.yaw)
        if abs(e) > 0.5 * math.pi:
            e -= math.copysign(math.pi, e)
        return e

    def _numerical_fault(self) -> str | None:
        body = self.world.robot.body
        vals = (body.position.x, body.position.y, body.angle, body.velocity.x, body.velocity.y,
                body.angular_velocity)
        what = None
        if not all(math.isfinite(v) for v in vals):
            what = "non-finite robot state"
        elif math.hypot(body.velocity.x, body.velocity.y) > (
                ABSURD_SPEED_FACTOR * self.cfg.robot.max_wheel_speed):
            what = f"robot speed {math.hypot(body.velocity.x, body.velocity.y):.3g} m/s is absurd"
        if what is None:
            return None
        warnings.warn(f"VortexClimbEnv: {what}; episode ended as 'numerical'", RuntimeWarning,
                      stacklevel=3)
        return "numerical"

    def _termination(self, pos: tuple[float, float]) -> str | None:
        x0, y0, x1, y1 = self.panel
        tc: TetherConfig = self.cfg.tether
        if self.world.detached:
            return "detached"
        if not (x0 <= pos[0] <= x1 and y0 <= pos[1] <= y1):
            return "off_surface"
        if self.world.tether.extension > tc.overstretch:
            return "tether_overstretch"
        if abs(self.world.robot.yaw - self.yaw0) > tc.twist_limit:
            return "tether_twist"
        err = self.task.tracking_error(pos)
        if err > self.task_cfg.lost_distance:
            return "lost_path"
        if self.task.done and err < self.task_cfg.finish_radius:
            return "completed"
        return None

    def _info(self, reason: str | None, terms: dict, reward: float) -> dict[str, Any]:
        world, task = self.world, self.task
        robot = world.robot
        pos = robot.position
        return {
            "position": np.array(pos),
            "yaw": robot.yaw,
            "speed": robot.forward_speed(),
            "reference": np.array(task.reference()),
            "cross_track_error": abs(task.cross_track(pos)),
            "tracking_error": task.tracking_error(pos),
            "heading_error": self._heading_error(),
            "segment": KIND_NAMES[task.kind[task.idx]],
            "label": str(task.labels[task.idx]),
            "scan": bool(task.scan[task.idx]),
            "v_ref": float(task.v_ref[task.idx]),
            "adhesion_force": world.edf.force,
            "adhesion_force_measured": self._reading.f_va,
            "adhesion_ref": self.f_ref,
            "throttle": world.edf.throttle,
            "normal_force": world.normal_force,
            "wheels_lifted": sum(robot.lifted),
            "coverage": task.coverage,
            "tether_force": world.tether.magnitude,
            "tether_twist": robot.yaw - self.yaw0,
            "energy": world.throttle_energy,
            "time": world.time,
            "step": self.steps,
            "rewards": terms,
            "termination_reason": reason,
        }


def _as(cls, value):
    """A config object from ``None`` (defaults), an instance, or a nested mapping."""
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        return from_dict(cls, value)
    raise ValueError(f"{cls.__name__} expected (or a dict), got {type(value).__name__}")
