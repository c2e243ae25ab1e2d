"""The Gymnasium environment: a tethered vortex robot following a coverage path on a panel."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from vortex_env.config import PhysicsConfig, RewardConfig, TaskConfig
from vortex_env.envs import observation as O
from vortex_env.envs.episode import (  # noqa: F401  (the constants: importable from here too)
    ABSURD_SPEED_FACTOR,
    FALL_SPEED_FACTOR,
    PENETRATION_LIMIT,
    RESET_OPTIONS,
    alignment_error,
    as_config,
    check_start,
    checked_seed,
    clipped_action,
    heading_error,
    numerical_fault,
    reset_step,
    resolve_options,
    split_start_options,
    step_info,
    termination,
)
from vortex_env.envs.episode_setup import new_episode
from vortex_env.envs.layout import plan_layout, scenario_k_comp, warn_if_turns_slide
from vortex_env.envs.reward import TERMS as REWARD_TERMS
from vortex_env.envs.reward import step_reward
from vortex_env.envs.step_state import StepState
from vortex_env.physics.adhesion import critical_force_imu, reference_force
from vortex_env.physics.world import World
from vortex_env.scenarios import (
    DEFAULT_SCENARIO,
    RandomizationConfig,
    ScenarioConfig,
    resolve_scenario,
)

#: the env's own keyword arguments; every other keyword is a ``ScenarioConfig`` field
ENV_KEYWORDS = ("scenario", "path_kind", "render_mode", "physics", "task", "reward",
                "randomization")

_cos, _sin, _hypot = math.cos, math.sin, math.hypot


class VortexClimbEnv(gym.Env[np.ndarray, np.ndarray]):
    """A skid-steer vortex climbing robot following the paper's sawtooth or pulse coverage path.

    The robot (2.21 kg, four servo-driven wheels, an EDF pressing it on) drives in the plane of a
    flat panel of inclination ``alpha`` (0 deg floor, 90 deg wall, 180 deg ceiling); pymunk
    simulates it at ``physics_dt`` inside each control period ``T_s`` = 0.02 s. The reference point
    p_ref runs along the planned trajectory (``paths``); the task is to stay on it, aligned, and
    attached. With ``surface="cylinder"`` the panel is a cylinder's unrolled surface (a fuselage,
    a pipe, a tank): the local inclination varies with the position (``physics/cylinder.py``,
    ``physics/curved.py``; ``inclination_deg`` is then not given: a ``ValueError``).

    ## Action Space

    ``Box(-1, 1, (2,), float32)``, or ``(3,)`` with ``adhesion="agent"``. Out-of-range values are
    clipped; a wrong shape or a non-finite value is a ``ValueError``. An action of another dtype
    (float64, a list) is rounded to float32 first: it gives the episode of its float32 copy.

    | idx | action | unit |
    |-----|--------|------|
    | 0 | left wheel-speed command, fraction of the max wheel speed (0.18 m/s) | - |
    | 1 | right wheel-speed command, fraction of the max wheel speed | - |
    | 2 | (``adhesion="agent"`` only) throttle: [-1, 1] maps to [0, 1] | - |

    ## Observation Space

    ``Box`` of 28 float32 in the robot's body frame (x forward, y left), built from noisy sensors;
    see :mod:`vortex_env.envs.observation` for the index table (index, meaning, unit, range):
    p_ref and 3 look-ahead points, heading error, segment heading, cross-track error, speed, yaw
    rate, segment kind (scan/transit/pause), v_ref, measured F_VA, F_ref, throttle, cos(alpha),
    down-slope direction, tether pull, progress, and the segment's direction as a unit vector
    (continuous where the segment heading angle wraps at +-pi: when driving backwards).

    ## Rewards

    The weighted sum of the named terms below (:data:`vortex_env.envs.reward.TERMS`, in this
    order) with the weights of ``RewardConfig`` (its field of each term's name; the defaults
    in the last column); ``info["rewards"]`` holds the unweighted terms of the step.

    | term | per step | range | weight |
    |------|----------|-------|--------|
    | tracking | ``1 - min(tracking_error / tracking_scale, 1)`` | [0, 1] | 1 |
    | heading | ``-min(abs(e_delta) / (pi/2), 1)`` on scan segments, else 0 | [-1, 0] | 0.3 |
    | cross_track | ``-min(cross_track_error / cross_track_scale, 1)`` on scan | [-1, 0] | 0.5 |
    | coverage | coverage gained this step (sums to the final coverage) | [0, 1] | 20 |
    | progress | fraction of the trajectory p_ref advanced this step | [0, 1] | 5 |
    | effort | ``-mean(action^2)`` | [-1, 0] | 0.01 |
    | smoothness | ``-mean((action - previous action)^2)`` | [-4, 0] | 0.05 |
    | energy | ``-(EDF power / max power)`` | [-1, 0] | 0.02 |
    | terminal | -1 on detached, off_surface, lost_path, tether_*, numerical | {-1, 0} | 50 |
    | completion | +1 when the path is completed | {0, 1} | 20 |
    | alignment | ``-abs(segment heading - yaw) / (pi/2)``, either way, every step | [-1, 0] | 0 |

    ``info["cross_track_error"]`` (and the ``cross_track`` term, and the metrics) is the distance
    to the reference polyline near p_ref: its current segment and the one on either side, so that
    a robot lagging p_ref round a waypoint, still on the segment before, is not counted off the
    path (to the current segment alone it would read up to ~17 mm at the paper's line starts).

    ## Starting State

    At the path's first waypoint, facing along the first segment, wheels at rest. In the
    calibrated world the fan starts at rest and the onboard adhesion PI spins it up while the
    robot is held for ``physics.edf.spinup_hold`` (1.5 s: 75 steps in which the wheels do not
    move and p_ref waits at the first point; the episode's time limit is longer by as much);
    with ``fidelity="ideal"`` the fan starts at the steady state of F_ref. With
    ``randomize=True`` the
    physical parameters and the start pose are sampled (``RandomizationConfig``); the reset
    ``info["randomized"]`` reports the sampled values. ``reset(options={"start": "random"})``
    (or ``"segment"``, ``"corner"``, ``{"start_index": k}``) starts that episode part-way along
    the trajectory, p_ref there and the robot on it, or behind it with ``start_lag``
    (``vortex_env.envs.start``;
    ``info["start_index"]`` says where).

    ``reset(seed=s)`` gives the same episode for the same ``s``, bit for bit (sensor noise and
    randomization come from the env's ``np_random``). ``reset()`` without a seed continues that
    stream (as in Gymnasium): its episode depends on what ran before. ``reset`` does not seed
    ``action_space``; seed it too (``env.action_space.seed(s)``) for reproducible samples.

    ## Episode End

    Terminated with ``info["termination_reason"]``: ``"completed"`` (p_ref at the last point and
    the robot within ``finish_radius``), ``"detached"`` (normal force <= 0), ``"off_surface"``
    (beyond the panel), ``"lost_path"`` (tracking error > ``lost_distance``),
    ``"tether_overstretch"``, ``"tether_twist"`` (|net yaw| > ``twist_limit``, with a tether),
    ``"numerical"`` (non-finite state, or faster than ``episode.speed_limit``: 10x the wheels'
    top speed plus 2x a free fall along the panel, so a real slide ends as ``"lost_path"``; a
    warning says what). Truncated at ``time_limit_factor`` (1.5) times the trajectory's duration
    (by the env itself: ``env.spec.max_episode_steps`` is None). ``step()`` after the end is a
    ``RuntimeError``: call ``reset()``. A pickled or deep-copied env continues an episode, but
    not bit for bit: pymunk does not save the solver's accumulated impulses (its warm start).

    ## Arguments

    ``gymnasium.make("vortex_env:VortexSawtooth-v0", scenario=..., inclination_deg=...,
    area_yaw_deg=..., adhesion="auto"|"agent", tether="none"|"lumped"|"chain",
    reference="time"|"progress", randomize=False, noise=True, obstacles=(...),
    fidelity="calibrated"|"ideal", render_mode=None|"rgb_array"|"human")``. ``fidelity``:
    the calibrated world has the non-idealities of a real robot (motion-capture latency, the
    EDF's vibration, servo and contact limits, a tether load cell, the spin-up; each a field of
    ``PhysicsConfig``, identified on the paper's Fig. 7 where the paper allows:
    docs/REPRODUCTION.md); ``"ideal"`` is ``PhysicsConfig.ideal()``, all of them off. Any
    other ``ScenarioConfig`` field (``area_length``, ``zeta``, ``v_scan``, ...) may be given
    too; ``physics``, ``task``, ``reward`` and ``randomization`` take config objects or nested
    dicts. An unknown keyword is a ``ValueError``
    that names it. ``reset(options={"scenario": name, <field>: value})`` changes the scenario from
    that episode on: a new preset with this env's ``gymnasium.make`` keywords (``tether``,
    ``noise``, ...) and then the options' fields over it. A reset whose options are rejected
    raises and leaves the env as it was. With a ``render_mode`` the env records the trail and
    the strip charts' samples every step (``render_history``), so a frame drawn at any time
    shows the whole episode so far.

    ## Version History

    * v0: in development; no release is tagged yet, so the ids stay ``-v0`` (``docs/API.md``).
      Every change of behaviour is listed in ``CHANGELOG.md``: a model or a result from before
      an entry may not load, or may differ.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 50}

    def __init__(self, scenario: str | ScenarioConfig | None = None, *, path_kind: str = "sawtooth",
                 render_mode: str | None = None,
                 physics: PhysicsConfig | Mapping | None = None,
                 task: TaskConfig | Mapping | None = None,
                 reward: RewardConfig | Mapping | None = None,
                 randomization: RandomizationConfig | Mapping | None = None,
                 **overrides: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}; choose None or one of "
                             f"{self.metadata['render_modes']}")
        self.render_mode = render_mode
        #: the physics given to the constructor; ``physics_cfg`` is it under the fidelity level
        self.physics_given = as_config(PhysicsConfig, physics)
        self.physics_cfg = self.physics_given
        self.task_cfg = as_config(TaskConfig, task)
        self.reward_cfg = as_config(RewardConfig, reward)
        self.randomization_cfg = as_config(RandomizationConfig, randomization)
        if path_kind not in DEFAULT_SCENARIO:
            raise ValueError(f"path_kind={path_kind!r}; choose one of {list(DEFAULT_SCENARIO)}")
        name = scenario if scenario is not None else DEFAULT_SCENARIO[path_kind]
        self.scenario = resolve_scenario(name, overrides, also_valid=ENV_KEYWORDS)
        self._make_overrides = dict(overrides)  # kept when reset options switch the preset
        self._configure(self.scenario)
        n_act = 3 if self.scenario.adhesion == "agent" else 2
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), np.float32)
        self._action_shape = (n_act,)
        lo, hi = O.bounds(self.task_cfg.obs_position_range)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float32)
        self._lookahead = tuple(int(k) for k in self.task_cfg.lookahead_steps[: O.N_LOOKAHEAD])
        self._renderer = None
        #: the trail and chart samples frames draw, recorded every step (None: no render mode)
        self.render_history = None if render_mode is None else _history()
        self.world: World | None = None
        self._end_reason: str | None = None  # why the episode ended ("truncated" at the time
        # limit); set: step() needs a reset() first
        # frames at the control rate (human-mode clock, RecordVideo) [1/s]
        self.metadata = {**self.metadata,
                         "render_fps": round(1.0 / self.physics_cfg.sim.control_dt)}

    # ------------------------------------------------------------------ configuration
    def _configure(self, sc: ScenarioConfig, start=None) -> None:
        """Make scenario ``sc`` the env's, with its layout (path, trajectory, task, panel,
        tether, start pose); on an error (the planner's, a tether that cannot reach the
        start, a ``start`` beyond the new trajectory) nothing is changed."""
        physics = self.physics_given.ideal() if sc.fidelity == "ideal" else self.physics_given
        lay = plan_layout(sc, physics, self.task_cfg)
        check_start(start, lay.task)
        k_comp = scenario_k_comp(sc, physics, lay.path.waypoints)
        warn_if_turns_slide(sc, physics, lay.path.waypoints, k_comp)
        self.physics_cfg = physics
        #: the compensator gain K [-] the episodes run with (``scenario.k_comp``, or its default)
        self.k_comp = k_comp
        self.scenario, self.path, self.trajectory, self.task = (sc, lay.path, lay.trajectory,
                                                                lay.task)
        self.max_steps, self.panel, self.start_pose = lay.max_steps, lay.panel, lay.start_pose
        self.tether_anchor, self.tether_length = lay.tether_anchor, lay.tether_length

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: ``(observation, info)``. ``seed`` (an int >= 0) seeds the episode;
        ``options`` may switch the scenario or set its fields (see the class docstring)."""
        seed = checked_seed(seed)  # checked first: a rejected reset changes nothing
        start, options = split_start_options(options)  # this reset only (envs.start)
        if options:  # before reseeding: rejected options change nothing, not even the seed
            self._apply_options(options, start)
        check_start(start, self.task)
        super().reset(seed=seed)
        sc = self.scenario
        new = new_episode(self, start, self.np_random)
        #: the episode's physics: ``physics_cfg`` as sampled by the randomisation (or itself)
        self.episode_physics = new.physics
        self.world, self.sensors, self.adhesion = new.world, new.sensors, new.adhesion
        self.episode_constants = new.constants
        self._f_ref0 = new.f_ref0  # F_ref at the start pose [N]
        self.throttle = new.throttle0
        self.task.reset(new.start_index)
        self.yaw0 = yaw0 = new.yaw0
        self.steps = 0
        self._end_reason = None
        self._prev_action = [0.0] * self.action_space.shape[0]  # float32 values, as floats
        self._reading = self._read()
        self._prev_xy = (self._reading.x, self._reading.y)
        self._speed_meas = 0.0
        self.f_ref = self._measured_f_ref()
        self._obs_list = O.observation_list(self._reading, self.task, self._lookahead, 0.0,
                                            self.f_ref, self.throttle,
                                            self._tether_reading(self.world.robot.yaw))
        step = reset_step(self.world, self.task, yaw0, self._reading.f_va, self.f_ref)
        info = step_info(self.world, self.task, step, dict.fromkeys(REWARD_TERMS, 0.0))
        if sc.randomize:
            info["randomized"] = new.randomized
        if start is not None:
            info["start_index"] = new.start_index
        if self.render_history is not None:
            self.render_history.clear()
            self.render_history.record(self)
        if self.render_mode == "human":
            self.render()
        return self._obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One control period (``physics.sim.substeps`` physics steps): ``(observation, reward,
        terminated, truncated, info)``."""
        # Speed: the per-step work is plain Python on floats, the robot's state is read from
        # Chipmunk once (Robot.state), and numpy is used only where an array is handed out; no
        # min/max builtins or comprehensions on scalars (a call each), constants per episode.
        act = clipped_action(action, self._action_shape)  # float32 values, as floats
        world = self.world
        if world is None:
            raise RuntimeError("call reset() before step()")
        if self._end_reason is not None:
            raise RuntimeError("step() after the episode ended (terminated or truncated); "
                               "call reset() first")
        task = self.task
        ep = self.episode_constants
        if ep.agent_throttle:
            self.throttle = 0.5 * (act[2] + 1.0)
        else:
            self.throttle = self.adhesion(self._reading.f_va, self.f_ref)
        held = world.held_steps > 0  # this period is part of the spin-up: the robot is held
        world.step(act[0], act[1], self.throttle)
        self.steps += 1
        x, y, yaw, vx, vy, w = state = world.robot.state()
        reason = numerical_fault(world, state, ep.speed_limit)
        pos = (x, y)
        f_va = world.edf.force
        if reason is None:
            if held:  # the trajectory starts when the robot is released
                advanced, cov_gain = 0, 0.0
            else:
                advanced = task.advance(pos)
                cov_gain = task.update_coverage(pos)
            self._reading = r = self.sensors.read(x, y, yaw, w, ep.alpha, f_va, ep.gravity,
                                                  world.edf.throttle)
            px, py = self._prev_xy
            self._speed_meas = ((r.x - px) * _cos(r.yaw)
                                + (r.y - py) * _sin(r.yaw)) / ep.control_dt
            self._prev_xy = (r.x, r.y)
            self.f_ref = f_ref = self._measured_f_ref()
            self._obs_list = O.observation_list(r, task, self._lookahead, self._speed_meas,
                                                f_ref, self.throttle, self._tether_reading(yaw))
        else:
            advanced, cov_gain = 0, 0.0
        idx = task.idx
        view = task.view
        rx, ry = view.px[idx], view.py[idx]  # p_ref
        err = _hypot(x - rx, y - ry)  # tracking error
        step = StepState(state, rx, ry, err, heading_error(x, y, yaw, rx, ry, err),
                         abs(task.cross_track(pos)), yaw - self.yaw0, self.steps,
                         self._reading.f_va, self.f_ref, world.edf.throttle, view.scan[idx],
                         cov_gain, advanced / ep.progress_den, act, self._prev_action, reason,
                         alignment_error(task, yaw))
        if reason is None and not held:
            step.reason = reason = termination(world, task, step, ep)
        reward, terms = step_reward(step, self.reward_cfg, ep.power_exponent,
                                    ep.reward_weights)  # = (weighted_sum(terms), terms)
        self._prev_action = act  # float32 values (the action was rounded on entry)
        truncated = reason is None and self.steps >= self.max_steps + ep.hold_steps
        if reason is not None or truncated:
            self._end_reason = reason or "truncated"
        info = step_info(world, task, step, terms)
        if self.render_history is not None:
            self.render_history.record(self)
        if self.render_mode == "human":
            self.render()
        return self._obs, float(reward), reason is not None, truncated, info

    @property
    def prev_action(self) -> np.ndarray:
        """The previous step's clipped action (float32; zeros after a reset)."""
        return np.array(self._prev_action, dtype=np.float32)

    @property
    def _obs(self) -> np.ndarray:
        """The last observation: a new float32 array, clipped to the observation space.

        = ``np.clip(float64 obs, low, high).astype(float32)``: the bounds are float32 numbers
        and rounding is monotonic, so clipping after the cast gives the same values (NaN kept).
        """
        space = self.observation_space
        return O.as_array(self._obs_list, space.low, space.high)

    def render(self) -> np.ndarray | None:
        """The frame (``rgb_array``: 600 x 600 x 3 uint8), or None (``human``: in the window)."""
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode=None")
            return None
        if self._renderer is None:
            from vortex_env.envs.render import Renderer

            self._renderer = Renderer(self, self.render_mode)
        return self._renderer.render()

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_renderer"] = None  # pygame surfaces: a copy opens its own on its first render()
        return state

    def close(self) -> None:
        """Close the renderer (and its window)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ internals
    def _apply_options(self, options: Mapping[str, Any], start=None) -> None:
        self._configure(resolve_options(self.scenario, options, self._make_overrides), start)

    def _read(self):
        x, y, yaw, _, _, w = self.world.robot.state()
        ep = self.episode_constants
        return self.sensors.read(x, y, yaw, w, ep.alpha, self.world.edf.force, ep.gravity,
                                 self.world.edf.throttle)

    def _tether_reading(self, yaw: float) -> tuple[float, float]:
        """The tether load cell's reading of the pull on a robot at true ``yaw`` [rad],
        surface frame [N] (zero: no tether)."""
        px, py = self.world.tether.pull
        return self.sensors.tether_reading(px, py, yaw, self.episode_constants.has_tether)

    def _measured_f_ref(self) -> float:
        """F_ref from the IMU angles with the nominal mass and friction (the robot's own model)."""
        mass, mu, g, k_comp = self.episode_constants.f_ref_model
        r = self._reading
        return reference_force(critical_force_imu(mass, mu, r.phi, r.theta, g), k_comp)


def _history():
    """A new render ``History`` (imported here: the drawing package loads only when used)."""
    from vortex_env.envs.render.history import History

    return History()
