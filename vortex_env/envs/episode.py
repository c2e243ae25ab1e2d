"""The env's per-step bookkeeping besides observation and reward: the numerical guard, the
termination checks, the ``info`` dict (its keys: ``docs/API.md``), and the parsing of reset
options and config arguments.

Plain functions of the env's parts, called by :class:`~vortex_env.envs.climb_env.VortexClimbEnv`
once per step; SI units throughout.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np

from vortex_env.config import from_dict, unknown_key_error
from vortex_env.envs.start import (  # noqa: F401  (check_start ...: climb_env imports them here)
    START_OPTIONS,
    check_start,
    draw_start,
    split_start_options,
)
from vortex_env.envs.step_state import EpisodeConstants, StepState
from vortex_env.envs.task import KIND_NAMES, CoverageTask
from vortex_env.physics.world import World
from vortex_env.scenarios import ScenarioConfig, resolve_scenario

#: reset options besides the scenario fields (the start options: ``vortex_env.envs.start``)
RESET_OPTIONS = ("scenario", *START_OPTIONS)
#: speed beyond which the state counts as numerically broken: this factor times the max wheel
#: speed, plus this factor times the speed of a free fall along the panel's diagonal [-]
ABSURD_SPEED_FACTOR = 10.0
FALL_SPEED_FACTOR = 2.0
#: overlap of the robot with an obstacle that counts as a solver failure [m]
PENETRATION_LIMIT = 0.01

_TWO_PI = 2.0 * math.pi
_FLOAT32 = np.dtype(np.float32)
_isfinite = math.isfinite
_cos, _sin = math.cos, math.sin
_empty = np.empty
_hypot = math.hypot


def direction_filtered(angle: float) -> float:
    """``angle`` [rad] wrapped (``observation.wrap``), then folded by the direction filter: an
    error of more than pi/2 is one of less than pi/2 driving backwards; in [-pi/2, pi/2]."""
    e = (angle + math.pi) % _TWO_PI - math.pi
    if abs(e) > 0.5 * math.pi:
        e -= math.copysign(math.pi, e)
    return e


def heading_error(x: float, y: float, yaw: float, rx: float, ry: float, dist: float) -> float:
    """True e_delta of a robot at ``(x, y)``, ``yaw`` towards p_ref ``(rx, ry)`` at ``dist``,
    after the direction filter, in [-pi/2, pi/2] [rad]."""
    if dist < 1e-9:
        return 0.0
    return direction_filtered(math.atan2(ry - y, rx - x) - yaw)


def alignment_error(task: CoverageTask, yaw: float) -> float:
    """How far ``yaw`` [rad] is from the direction of p_ref's segment, driving forwards or
    backwards along it (the direction filter), in [0, pi/2] [rad]."""
    return abs(direction_filtered(task.view.seg_heading[task.view.seg[task.idx]] - yaw))


def speed_limit(max_wheel_speed: float, gravity: float,
                panel: tuple[float, float, float, float]) -> float:
    """The speed [m/s] beyond which the robot's state counts as numerically broken.

    ``ABSURD_SPEED_FACTOR`` times the max wheel speed [m/s] plus ``FALL_SPEED_FACTOR`` times
    ``sqrt(2 g d)``, the speed of a free fall [m/s] along the panel's diagonal ``d`` [m]: a robot
    that loses its grip on a wall really does slide faster than it can drive, and that is a
    ``lost_path`` or ``off_surface``, not a solver failure.
    """
    x0, y0, x1, y1 = panel
    fall = math.sqrt(2.0 * abs(gravity) * math.hypot(x1 - x0, y1 - y0))
    return ABSURD_SPEED_FACTOR * max_wheel_speed + FALL_SPEED_FACTOR * fall


def numerical_fault(world: World, state: tuple[float, ...], max_speed: float) -> str | None:
    """``"numerical"`` (with a warning) for a non-finite or absurd robot ``state`` (see
    ``Robot.state``), else None; ``max_speed`` is :func:`speed_limit` [m/s]."""
    x, y, yaw, vx, vy, w = state
    what = world.fault
    if what is not None:
        pass
    # a finite sum means every term is finite; a non-finite one is looked at term by term
    elif not (_isfinite(x + y + yaw + vx + vy + w) or (
            _isfinite(x) and _isfinite(y) and _isfinite(yaw) and _isfinite(vx)
            and _isfinite(vy) and _isfinite(w))):
        what = "non-finite robot state"
    elif _hypot(vx, vy) > max_speed:
        what = f"robot speed {_hypot(vx, vy):.3g} m/s is absurd"
    elif world.obstacle_shapes:
        depth = world.penetration()
        if depth > PENETRATION_LIMIT:
            what = f"robot penetrates an obstacle by {1000 * depth:.1f} mm"
    if what is None:
        return None
    warnings.warn(f"VortexClimbEnv: {what}; episode ended as 'numerical'", RuntimeWarning,
                  stacklevel=3)
    return "numerical"


def termination(world: World, task: CoverageTask, step: StepState,
                ep: EpisodeConstants) -> str | None:
    """The termination reason of the robot of ``step`` (its position, net yaw and tracking
    error) in the panel and under the limits of ``ep``, or None."""
    x, y = step.state[0], step.state[1]
    x0, y0, x1, y1 = ep.panel
    if world.robot.normal_force <= 0.0:
        return "detached"
    if not (x0 <= x <= x1 and y0 <= y <= y1):
        return "off_surface"
    tether_cfg = ep.tether_cfg
    if world.tether.extension > tether_cfg.overstretch:
        return "tether_overstretch"
    if abs(step.twist) > tether_cfg.twist_limit and world.tether.name != "none":  # no cable
        return "tether_twist"
    err = step.tracking_error
    task_cfg = ep.task_cfg
    if err > task_cfg.lost_distance:
        return "lost_path"
    if task.idx >= task.n - 1 and err < task_cfg.finish_radius:
        return "completed"
    return None


def reset_step(world: World, task: CoverageTask, yaw0: float, f_va_measured: float,
               f_ref: float) -> StepState:
    """The :class:`StepState` of a reset: the robot where it starts (``yaw0`` [rad]), p_ref at
    the task's first point, no action yet; the measured F_VA and F_ref [N]."""
    state = world.robot.state()
    x, y, yaw = state[0], state[1], state[2]
    rx, ry = task.reference()
    err = math.hypot(x - rx, y - ry)
    return StepState(state, rx, ry, err, heading_error(x, y, yaw, rx, ry, err),
                     abs(task.cross_track((x, y))), yaw - yaw0, 0, f_va_measured, f_ref,
                     world.edf.throttle, alignment_error=alignment_error(task, yaw))


def step_info(world: World, task: CoverageTask, step: StepState,
              terms: dict[str, float]) -> dict[str, Any]:
    """The info dict of a step or reset (keys: ``docs/API.md``) from ``step`` and the reward's
    unweighted ``terms``."""
    robot, edf, tether = world.robot, world.edf, world.tether
    x, y, yaw, vx, vy, _ = step.state
    idx = task.idx
    view = task.view
    position = _empty(2)  # = np.array((x, y)), filled item by item: no sequence to inspect
    position[0], position[1] = x, y
    reference = _empty(2)
    reference[0], reference[1] = step.ref_x, step.ref_y
    return {
        "position": position,
        "yaw": yaw,
        "speed": vx * _cos(yaw) + vy * _sin(yaw),  # robot.forward_speed()
        "reference": reference,
        "cross_track_error": step.cross_track_error,
        "tracking_error": step.tracking_error,
        "heading_error": step.heading_error,
        "segment": KIND_NAMES[view.kind[idx]],
        "scan": view.scan[idx],
        "v_ref": view.v_ref[idx],
        "adhesion_force": edf.force,
        "adhesion_force_measured": step.f_va_measured,
        "adhesion_ref": step.f_ref,
        "throttle": edf.throttle,
        "normal_force": robot.normal_force,
        "wheels_lifted": robot.n_lifted,
        "wheels_sliding": robot.wheel_sliding.count(True),  # wheels in sliding friction
        "coverage": task.coverage,
        "tether_force": tether.magnitude,
        "tether_twist": step.twist,
        "energy": world.throttle_energy,
        "time": world.time,
        "step": step.steps,
        "rewards": terms,
        "termination_reason": step.reason,
    }


def resolve_options(current: ScenarioConfig, options: Mapping[str, Any],
                    kept: Mapping[str, Any] | None = None) -> ScenarioConfig:
    """The scenario of ``reset(options=...)``: ``{"scenario": name, <field>: value, ...}`` over
    ``current``; a new preset ``name`` gets the fields in ``kept`` (the env's ``gymnasium.make``
    keywords) first, then the options'. An unknown key or a change of the action space is a
    ``ValueError``."""
    options = dict(options)
    name = options.pop("scenario", current)
    valid = list(RESET_OPTIONS) + list(ScenarioConfig.__dataclass_fields__)
    for key in options:
        if key not in valid:
            raise unknown_key_error("reset option", key, valid)
    if not isinstance(name, ScenarioConfig) and kept:
        options = {**kept, **options}
    new = resolve_scenario(name, options)
    if new.adhesion != current.adhesion:
        raise ValueError(f"reset option adhesion={new.adhesion!r} would change the action "
                         f"space; make a new env instead (now {current.adhesion!r})")
    return new


def as_config(cls, value):
    """A config object from ``None`` (defaults), an instance, or a nested mapping."""
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        return from_dict(cls, value)
    raise ValueError(f"{cls.__name__} expected (or a dict), got {type(value).__name__}")


def checked_seed(seed: Any) -> int | None:
    """``reset``'s seed as an int (a numpy integer too); anything but an int >= 0 or None is a
    ``ValueError``."""
    if seed is None:
        return None
    if isinstance(seed, np.integer):
        seed = int(seed)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed={seed!r} must be an int >= 0 (or None)")
    return seed


def clipped_action(action: Any, shape: tuple[int, ...]) -> list[float]:
    """A step's ``action`` rounded to float32 (a float64 or longdouble action of the same values
    then gives the same episode as its float32 copy) and clipped to [-1, 1], as floats; a wrong
    ``shape``, non-numbers or a non-finite value is a ``ValueError``."""
    if type(action) is np.ndarray and action.dtype is _FLOAT32:
        a = action
    else:
        a = as_float32_action(action)
    if a.shape != shape:
        raise ValueError(f"action has shape {a.shape}; expected {shape}")
    act = a.tolist()
    # a finite sum means finite terms; otherwise each is looked at (a sum can overflow)
    if not (_isfinite(sum(act)) or all(map(_isfinite, act))):
        raise ValueError(f"action {act} has a non-finite value")
    for x in act:
        if not -1.0 <= x <= 1.0:
            return [-1.0 if x < -1.0 else (1.0 if x > 1.0 else x) for x in act]  # np.clip
    return act


def as_float32_action(action: Any) -> np.ndarray:
    """An action that is not a float32 array, clipped to [-1, 1] and rounded to float32 (so it
    gives the episode of its float32 copy); not numbers, or non-finite values: ``ValueError``."""
    a = np.asarray(action)
    if a.dtype.kind not in "iuf":
        raise ValueError(f"action {action!r} must be numbers; got dtype {a.dtype}")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ValueError(f"action {a.tolist()} has a non-finite value")
    return np.clip(a, -1.0, 1.0).astype(np.float32)  # clipped first: 1e300 is not inf
