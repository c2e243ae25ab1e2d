"""A pursuit controller that turns in place at full wheel speed: not the paper's, a reference.

The paper's PID turns in place at the heading loop's pace (~0.1 rad/s at a wall-pulse corner), so
on a vertical wall the robot slides down while it turns and p_ref runs away: ``lost_path`` at the
first corner. This controller steers at one of the observation's look-ahead points: when the
heading error to it is above ``turn_threshold`` it spins in place with the wheels at
``turn_speed`` (the slide per radian is about the same at any turn rate, so a fast turn slides
least in time), otherwise it drives at ``speed_gain`` times the distance (up to full speed: it
catches up after a corner) with a proportional steer. With the fan's onboard PI (the default
``adhesion="auto"``) it completes ``wall-pulse`` and the vertical-lines wall sawtooth, which the
PID does not: it slides as far in the turn, then drives at full speed to catch p_ref up. The
hard case is feasible in this model. Its cross-track error on scan lines is larger than the
PID's (no integral, no direction filter: it always drives forwards).

Everything comes from the observation (:mod:`vortex_env.envs.observation`); no pymunk, no env
internals. Same ``predict`` interface as a stable-baselines3 model.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from baselines.tracking import PIDPolicy, as_observations, physics_of
from vortex_env.config import check_int, check_range
from vortex_env.envs import observation as O


@dataclass(frozen=True)
class PursuitConfig:
    """Gains of :class:`PursuitPolicy` (validated; the defaults complete wall-pulse)."""

    lookahead: int = 1  # look-ahead point steered at: 0, 1, 2 = TaskConfig.lookahead_steps [-]
    turn_threshold: float = 0.5  # heading error beyond which the robot turns in place [rad]
    turn_speed: float = 1.0  # wheel command of an in-place turn, fraction of max speed [-]
    speed_gain: float = 20.0  # forward command per distance to the look-ahead point [1/m]
    steer_gain: float = 0.5  # differential wheel command per heading error [1/rad]
    throttle: float = 1.0  # EDF throttle when the agent owns it (adhesion="agent") [0-1]

    def __post_init__(self) -> None:
        limits = {"lookahead": (0, O.N_LOOKAHEAD - 1), "turn_threshold": (0.0, math.pi),
                  "turn_speed": (0.0, 1.0), "speed_gain": (0.0, 1e3), "steer_gain": (0.0, 1e2),
                  "throttle": (0.0, 1.0)}
        for f in dataclasses.fields(self):
            lo, hi = limits[f.name]
            if f.name == "lookahead":
                check_int(f"PursuitConfig.{f.name}", self.lookahead, lo, hi)
            else:  # numpy scalars are numbers too
                check_range(f"PursuitConfig.{f.name}", getattr(self, f.name), lo, hi)


def pursuit_action(obs: np.ndarray, cfg: PursuitConfig) -> tuple[float, float]:
    """Wheel commands ``(left, right)`` in [-1, 1] for one observation (a pure function)."""
    k = O.LOOKAHEAD.start + 2 * cfg.lookahead
    bx, by = float(obs[k]), float(obs[k + 1])  # the look-ahead point, body frame [m]
    dist = math.hypot(bx, by)
    e = math.atan2(by, bx) if dist > 1e-6 else 0.0  # heading error to it [rad]
    if abs(e) > cfg.turn_threshold:
        s = math.copysign(cfg.turn_speed, e)
        left, right = -s, s
    else:
        v = min(1.0, cfg.speed_gain * dist)
        left, right = v - cfg.steer_gain * e, v + cfg.steer_gain * e
    return (min(1.0, max(-1.0, left)), min(1.0, max(-1.0, right)))


class PursuitPolicy:
    """:func:`pursuit_action` with a stable-baselines3 model's ``predict`` interface.

    Args:
        env: the env (possibly wrapped or vectorised); it says whether the agent owns the
            throttle (then the action's third entry is ``2 * throttle - 1``).
        config: the gains (default: ``PursuitConfig()``).
    """

    def __init__(self, env: Any = None, config: PursuitConfig | None = None) -> None:
        self.adhesion_agent = physics_of(env)[1]
        if config is not None and not isinstance(config, PursuitConfig):
            raise ValueError(f"config={config!r} must be a baselines.PursuitConfig (or None: "
                             "the defaults)")
        self.config = config if config is not None else PursuitConfig()

    def reset(self) -> None:
        """Nothing to forget: the controller has no state."""

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """Actions for one observation ``(28,)`` or a batch ``(n, 28)``; ``state`` is passed on."""
        obs = as_observations(observation)
        batch = obs[None] if obs.ndim == 1 else obs
        n_act = 3 if self.adhesion_agent else 2
        actions = np.empty((len(batch), n_act), dtype=np.float32)
        for i, ob in enumerate(batch):
            actions[i, :2] = pursuit_action(ob, self.config)
            if n_act == 3:
                actions[i, 2] = 2.0 * self.config.throttle - 1.0
        return (actions[0] if obs.ndim == 1 else actions), state


class PIDPursuitPolicy:
    """The paper's PID on scan segments, :class:`PursuitPolicy` on transits and pauses.

    An experiment, not the paper's: the PID keeps the scan lines, the pursuit takes the corners
    fast. The PID is stepped on every observation (its state follows the robot) and its action
    is used only on scan segments (observation entry ``IS_SCAN``). It completes all four
    evaluation presets, at mm-level cross-track on the scan lines that follow a fast corner.

    Args:
        env: as for :class:`PursuitPolicy`.
        pid: the scan-line policy (default: ``PIDPolicy(env)`` with the shipped gains).
        pursuit: the corner policy (default: ``PursuitPolicy(env)``).
    """

    def __init__(self, env: Any = None, pid: Any = None, pursuit: PursuitPolicy | None = None
                 ) -> None:
        self.pid = pid if pid is not None else PIDPolicy(env)
        self.pursuit = pursuit if pursuit is not None else PursuitPolicy(env)

    def reset(self) -> None:
        """Forget the PID's state."""
        self.pid.reset()

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """Actions for one observation ``(28,)`` or a batch ``(n, 28)``; ``state`` is passed on."""
        obs = np.asarray(observation)
        scan_action, _ = self.pid.predict(obs, episode_start=episode_start)
        corner_action, _ = self.pursuit.predict(obs)
        on_scan = (obs[..., O.IS_SCAN] > 0.5)[..., None]
        return np.where(on_scan, scan_action, corner_action).astype(np.float32), state
