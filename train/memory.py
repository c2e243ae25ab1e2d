"""Memory levers in the observation: previous actions, a leaky cross-track integral and a frame
stack, added to the env's 28 entries by a wrapper (the env's observation is unchanged); and,
built by the same wrapper though they are not memory, fine-scaled copies of the cross-track and
heading entries, and a mask that shows chosen env entries to the policy as 0.

The same ``MemoryFeatures`` builds the extra entries in training (``MemoryObservation``, a
gymnasium wrapper of each training and evaluation env) and when a saved model acts
(``MemoryPolicy``, around ``train.policies.LearnedPolicy``: it rebuilds them from the raw
observations and its own actions), so a model sees the same inputs in both.

Hyperparameter keys (all off by default):

- ``memory_prev_actions``: an int in [0, 8]: the last N actions taken (newest first; zeros after
  a reset);
- ``memory_ct_integral_s``: 0 (off) or a time constant ``tau`` in (0, 60] s: the leaky integral
  of the cross-track entry, ``I += dt * (ct - I / tau)`` [m s];
- ``memory_ct_integral_reset``: ``true`` (with the integral on): the integral restarts at 0 on
  a new segment (entry 9, the segment's heading relative to the robot, jumping by more than
  the PID's ``NEW_SEGMENT_JUMP`` between two decisions: 0.3 rad, ~4 rad/s over the longest
  decision, 80 ms, where the robot turns at < 1 rad/s), as the PID's cross-track integral does: an
  offset integrated on the last line says nothing of the next, which may run the other way;
- ``memory_ct_integral_band_m``: 0 (off) or a band ``b`` in (0, 0.1] m (with the integral on):
  the integral is held where ``|ct| >= b``, as the PID's is outside its 1 mm band, so that the
  centimetres of a corner's transient do not fill it;
- ``frame_stack``: an int in [1, 8] (1: off): the last K raw observations, oldest first (zeros
  before the reset), as SB3's ``VecFrameStack`` stacks them;
- ``fine_cross_track_m``: 0 (off) or a scale ``s`` in (0, 0.1] m: ``asinh(ct / s)`` of the
  newest cross-track entry (entry 10) [-], and, with the integral on, ``asinh(I / (T s))``
  [-], by default with ``T = tau``: the integral's mean ``I / tau``, the cross-track averaged
  over ~tau;
- ``fine_integral_s``: 0 (off: ``T = tau``) or a time scale ``T`` in (0, 60] s, with the
  integral and ``fine_cross_track_m`` on: the fine integral entry is ``asinh(I / (T s))``.
  With ``tau`` long (30 s) against a scan line and ``T`` short (3 s), it is an integrator the
  network can see: an offset held for ``T`` reads as the offset itself, and grows from there,
  where ``I / tau`` would read a tenth of it;
- ``fine_heading_rad``: 0 (off) or a scale ``h`` in (0, 0.5] rad: ``asinh(sin / h)`` of the
  newest sine of the heading relative to the segment (entry 27) [-];
- ``cross_track_observer_s``: 0 (off) or a time constant ``tau`` in (0, 10] s, with
  ``fine_cross_track_m`` on: the fine cross-track entry is that of an alpha-beta observer's
  estimate of the offset (``train.cross_track_observer``: the readings averaged over ~tau while
  following the heading's motion and the robot's sideways drift) instead of the newest
  reading. It reads the env's entries as the env gives them, hidden or not: ``hide_entries:
  [11]`` keeps the speed's noise (a differenced position) from the network and still drives
  the observer with it;
- ``lookahead_direction_m``: 0 (off) or a radius ``r0`` in (0, 0.1] m: the first look-ahead
  point's body position (entries 2-3, p_ref 0.5 s on) divided by ``max(|r|, r0)`` [-], two
  entries: its direction where it is farther than ``r0``, linear in its position nearer;
- ``hide_entries``: a list of distinct entry indices in [0, 27] (empty: off) that the policy
  sees as 0, in every frame (the observation keeps its size, so a model trained without the
  key can start a run with it: ``--init-from``).

Why hide the heading error (entry 8, the bearing ``atan2(y0, x0)`` of p_ref): its gain is
``1 / |p_ref - robot|``. A policy that rides within a millimetre of p_ref, as the tracking term
pays it to, sees it swing by radians for a tenth of a millimetre sideways, and jump between
+pi and -pi when p_ref falls behind the robot: steering on it is steering on a relay, a
limit cycle of ~0.4 mm. p_ref's body coordinates (entries 0-1) carry the same information
linearly. The PID keeps p_ref ~4 mm ahead, where the bearing is well-behaved.

Why the look-ahead direction: with entry 8 hidden a policy still has p_ref's and the look-ahead
points' body positions, but the turn a corner asks for is their bearing, a division the network
has to learn; the recipes that hide entry 8 turn at the floor pulse's first corner at a quarter
of the wheels' range and lose p_ref there. The look-ahead point's direction is that bearing as
a unit vector, continuous where the bearing wraps at +-pi (a robot driving backwards) and, by
``r0``, where the point comes to the robot (a pause).

Why the fine entries: VecNormalize divides each entry by its spread over training, and the
cross-track entry's is centimetres (a run's failures and its walls), so a 0.1 mm offset is
~0.003 of a unit of the network's input; ``asinh(ct / s)`` is linear below ``s`` and
logarithmic above, so sub-millimetre offsets stay visible next to the spread of the large ones.

Why the observer: the motion capture's 0.3 mm of position noise reaches the steering through
the fine cross-track entry, which a policy that pays for the last tenth of a millimetre weights
heavily (``python -m train.experiments.noise_gain``); the estimate averages the readings over
~tau while following the offset's own motion (the heading times the speed), so it lags little.

Why an integrator entry (``fine_integral_s``, the band, the restart): the calibrated world's
steering has a dead zone. Wheel commands are quantised (``servo.speed_quantum``) and the four
wheels' gains differ, so a small difference of the left and right commands may not turn the
robot at all: on the ceiling at the wheel command 0.336 (a policy's mean on the scan lines), no
turn for ``|right - left| <= 0.01`` on evaluation seed 1001, where wheels without the
mismatch turn at 0.004 rad/s for 0.005 (``python -m train.experiments.dead_zone --speed
0.336``, docs/LEVERS.md). A policy without integral action holds the offset at which its steering
reaches the zone's edge; the PID's cross-track integral grows until it crosses it.

Layout of the observation: ``frames (K x 28) | previous actions (N x n_act) | integral (1) |
fine cross-track (1) | fine integral (1) | fine heading (1) | look-ahead direction (2)`` (each
part only when on).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from baselines.tracking import NEW_SEGMENT_JUMP
from train.cross_track_observer import observe
from vortex_env.envs import observation as O

MEMORY_KEYS = ("memory_prev_actions", "memory_ct_integral_s", "frame_stack",
               "fine_cross_track_m", "fine_heading_rad", "lookahead_direction_m",
               "cross_track_observer_s", "memory_ct_integral_reset", "memory_ct_integral_band_m",
               "fine_integral_s", "hide_entries")
#: allowed ranges of the keys: previous actions [-], time constant [s], frames [-], the fine
#: entries' scales [m], [rad], the look-ahead direction's radius [m]
MAX_PREV_ACTIONS, MAX_TAU_S, MAX_FRAMES = 8, 60.0, 8
MAX_FINE_CT_M, MAX_FINE_HEADING_RAD, MAX_LOOKAHEAD_R0_M = 0.1, 0.5, 0.1
MAX_OBSERVER_TAU_S = 10.0  # the cross-track observer's time constant [s]


@dataclass(frozen=True)
class MemorySpec:
    """Which memory entries to add (see the module docstring)."""

    prev_actions: int = 0
    ct_integral_s: float = 0.0  # leak time constant [s]; 0: no integral
    frame_stack: int = 1
    fine_cross_track_m: float = 0.0  # scale of asinh(ct / s) [m]; 0: no such entry
    fine_heading_rad: float = 0.0  # scale of asinh(sin(heading) / h) [rad]; 0: no such entry
    lookahead_direction_m: float = 0.0  # radius r0 of the look-ahead direction [m]; 0: none
    cross_track_observer_s: float = 0.0  # the fine cross-track's observer tau [s]; 0: reading
    ct_integral_reset: bool = False  # restart the integral on a new segment
    ct_integral_band_m: float = 0.0  # integrate only while |ct| < this [m]; 0: always
    fine_integral_s: float = 0.0  # the fine integral entry's time scale T [s]; 0: tau
    hide_entries: tuple[int, ...] = ()  # env entries the policy sees as 0 (indices)

    def __post_init__(self) -> None:
        hide = self.hide_entries
        if not isinstance(hide, (list, tuple)) or any(
                isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < O.SIZE
                for i in hide) or len(set(hide)) != len(hide):
            raise ValueError(f"hide_entries={hide!r} is out of range; allowed a list of distinct "
                             f"entry indices in [0, {O.SIZE - 1}]")
        for key, value, lo, hi in (("memory_prev_actions", self.prev_actions, 0, MAX_PREV_ACTIONS),
                                   ("frame_stack", self.frame_stack, 1, MAX_FRAMES)):
            if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
                raise ValueError(f"{key}={value!r} is out of range; allowed an integer in "
                                 f"[{lo}, {hi}]")
        for key, value, hi, unit in (("memory_ct_integral_s", self.ct_integral_s, MAX_TAU_S, "s"),
                                     ("fine_cross_track_m", self.fine_cross_track_m,
                                      MAX_FINE_CT_M, "m"),
                                     ("fine_heading_rad", self.fine_heading_rad,
                                      MAX_FINE_HEADING_RAD, "rad"),
                                     ("lookahead_direction_m", self.lookahead_direction_m,
                                      MAX_LOOKAHEAD_R0_M, "m"),
                                     ("cross_track_observer_s", self.cross_track_observer_s,
                                      MAX_OBSERVER_TAU_S, "s"),
                                     ("memory_ct_integral_band_m", self.ct_integral_band_m,
                                      MAX_FINE_CT_M, "m"),
                                     ("fine_integral_s", self.fine_integral_s, MAX_TAU_S, "s")):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    value == 0 or 0 < value <= hi):
                raise ValueError(f"{key}={value!r} is out of range; allowed 0 (off) or "
                                 f"(0, {hi:g}] {unit}")
        if not isinstance(self.ct_integral_reset, bool):
            raise ValueError(f"memory_ct_integral_reset={self.ct_integral_reset!r} must be true "
                             "or false")
        if self.ct_integral_reset and not self.ct_integral_s > 0:
            raise ValueError("memory_ct_integral_reset=True needs memory_ct_integral_s > 0 (the "
                             "integral it restarts)")
        if self.ct_integral_band_m > 0 and not self.ct_integral_s > 0:
            raise ValueError(f"memory_ct_integral_band_m={self.ct_integral_band_m!r} needs "
                             "memory_ct_integral_s > 0 (the integral it gates)")
        if self.fine_integral_s > 0 and not (self.ct_integral_s > 0
                                             and self.fine_cross_track_m > 0):
            raise ValueError(f"fine_integral_s={self.fine_integral_s!r} needs "
                             "memory_ct_integral_s > 0 and fine_cross_track_m > 0 (the fine "
                             "integral entry it scales)")
        if self.cross_track_observer_s > 0 and not self.fine_cross_track_m > 0:
            raise ValueError(f"cross_track_observer_s={self.cross_track_observer_s!r} needs "
                             "fine_cross_track_m > 0 (the entry it estimates)")

    @property
    def active(self) -> bool:
        """Whether the wrapper changes the observation (an entry added or hidden)."""
        return (self.prev_actions > 0 or self.ct_integral_s > 0 or self.frame_stack > 1
                or self.fine_cross_track_m > 0 or self.fine_heading_rad > 0
                or self.lookahead_direction_m > 0 or len(self.hide_entries) > 0)

    @classmethod
    def from_mapping(cls, hp: dict[str, Any] | None) -> MemorySpec:
        """From hyperparameters or a run record's ``memory`` entry (keys ``MEMORY_KEYS``)."""
        hp = hp or {}
        return cls(prev_actions=hp.get("memory_prev_actions", 0),
                   ct_integral_s=hp.get("memory_ct_integral_s", 0.0),
                   frame_stack=hp.get("frame_stack", 1),
                   fine_cross_track_m=hp.get("fine_cross_track_m", 0.0),
                   fine_heading_rad=hp.get("fine_heading_rad", 0.0),
                   lookahead_direction_m=hp.get("lookahead_direction_m", 0.0),
                   cross_track_observer_s=hp.get("cross_track_observer_s", 0.0),
                   ct_integral_reset=hp.get("memory_ct_integral_reset", False),
                   ct_integral_band_m=hp.get("memory_ct_integral_band_m", 0.0),
                   fine_integral_s=hp.get("fine_integral_s", 0.0),
                   hide_entries=_entries(hp.get("hide_entries", ())))

    def record(self) -> dict[str, Any]:
        """The run record's ``memory`` entry (``from_mapping`` reads it back; the fine keys only
        when on, so that the records of runs without them are as before)."""
        d = asdict(self)
        out = {"memory_prev_actions": d["prev_actions"],
               "memory_ct_integral_s": d["ct_integral_s"], "frame_stack": d["frame_stack"]}
        for key in ("fine_cross_track_m", "fine_heading_rad", "lookahead_direction_m",
                    "cross_track_observer_s"):
            if d[key] > 0:
                out[key] = d[key]
        if self.ct_integral_reset:
            out["memory_ct_integral_reset"] = True
        if self.ct_integral_band_m > 0:
            out["memory_ct_integral_band_m"] = self.ct_integral_band_m
        if self.fine_integral_s > 0:
            out["fine_integral_s"] = self.fine_integral_s
        if self.hide_entries:
            out["hide_entries"] = list(self.hide_entries)
        return out


def _entries(value: Any) -> Any:
    """A YAML or JSON list of entry indices as a tuple (anything else as it is, for the check)."""
    return tuple(value) if isinstance(value, list) else value


class MemoryFeatures:
    """The augmented observations of ``n`` robots, built step by step.

    Args:
        spec: the entries to add.
        obs_space: the env's observation space (28 entries).
        n_act: the action size.
        dt: the control period [s].
    """

    def __init__(self, spec: MemorySpec, obs_space: spaces.Box, n_act: int, dt: float) -> None:
        self.spec, self.n_act, self.dt = spec, n_act, dt
        self._hidden = np.array(spec.hide_entries, dtype=np.intp)  # indices set to 0
        self.obs_size = int(obs_space.shape[0])
        lo = [np.tile(obs_space.low, spec.frame_stack),
              -np.ones(spec.prev_actions * n_act, dtype=np.float32)]
        hi = [np.tile(obs_space.high, spec.frame_stack),
              np.ones(spec.prev_actions * n_act, dtype=np.float32)]
        if spec.ct_integral_s > 0:  # |I| <= max |ct| * tau
            bound = float(obs_space.high[O.CROSS_TRACK]) * spec.ct_integral_s
            lo.append(np.array([-bound], dtype=np.float32))
            hi.append(np.array([bound], dtype=np.float32))
        ct_max = obs_space.high[O.CROSS_TRACK]  # |I / tau| <= max |ct| too
        fine_integral = spec.fine_cross_track_m if spec.ct_integral_s > 0 else 0.0
        # the fine integral entry shows I / T, T = fine_integral_s (else tau): |I / T| <=
        # max |ct| * tau / T
        self._integral_scale = spec.fine_integral_s or spec.ct_integral_s  # T [s]
        integral_bound = (ct_max * spec.ct_integral_s / self._integral_scale
                          if spec.ct_integral_s > 0 else 0.0)
        for scale, entry_bound in ((spec.fine_cross_track_m, ct_max),
                                   (fine_integral, integral_bound),
                                   (spec.fine_heading_rad, 1.0)):  # |sin| <= 1
            if scale > 0:
                bound = math.asinh(float(entry_bound) / scale)
                lo.append(np.array([-bound], dtype=np.float32))
                hi.append(np.array([bound], dtype=np.float32))
        if spec.lookahead_direction_m > 0:  # |r| / max(|r|, r0) <= 1 per axis
            lo.append(-np.ones(2, dtype=np.float32))
            hi.append(np.ones(2, dtype=np.float32))
        self.space = spaces.Box(np.concatenate(lo).astype(np.float32),
                                np.concatenate(hi).astype(np.float32), dtype=np.float32)
        self.frames = self.actions = self.integral = self.last_raw = None
        #: the observer and the integral's restart compare each observation with the last
        self._keeps_last = spec.cross_track_observer_s > 0 or spec.ct_integral_reset
        self.estimate = None  # the observer's cross-track estimate [m], (n,)
        self.drift = None  # the observer's sideways drift beyond the heading [m/s], (n,)

    def reset(self, obs: np.ndarray, rows: np.ndarray | None = None) -> None:
        """Start the episodes of ``rows`` (all: None) at observations ``obs`` ``(n, 28)``."""
        raw = np.atleast_2d(np.asarray(obs, dtype=np.float32))
        obs = self._hide(raw)
        n = obs.shape[0]
        if self.frames is None or self.frames.shape[0] != n:
            s = self.spec
            self.frames = np.zeros((n, s.frame_stack, self.obs_size), dtype=np.float32)
            self.actions = np.zeros((n, s.prev_actions, self.n_act), dtype=np.float32)
            self.integral = np.zeros(n, dtype=np.float64)
            self.estimate = np.zeros(n, dtype=np.float64)
            self.drift = np.zeros(n, dtype=np.float64)
            self.last_raw = np.zeros((n, self.obs_size), dtype=np.float32)
        rows = np.ones(n, dtype=bool) if rows is None else np.asarray(rows, dtype=bool)
        self.frames[rows] = 0.0
        self.frames[rows, -1] = obs[rows]
        self.actions[rows] = 0.0
        self.integral[rows] = 0.0
        self.estimate[rows] = raw[rows, O.CROSS_TRACK]
        self.drift[rows] = 0.0
        self.last_raw[rows] = raw[rows]
        self._integrate(obs, rows)

    def step(self, action: np.ndarray, obs: np.ndarray) -> None:
        """Record ``action`` ``(n, n_act)`` (clipped to [-1, 1]) and the observation it led to."""
        raw = np.atleast_2d(np.asarray(obs, dtype=np.float32))
        if self.spec.cross_track_observer_s > 0:
            self.estimate, self.drift = observe(self.estimate, self.drift, self.last_raw, raw,
                                                self.dt, self.spec.cross_track_observer_s)
        if self.spec.ct_integral_reset:  # a new segment: entry 9 jumps
            seg = O.SEGMENT_HEADING
            turn = raw[:, seg].astype(np.float64) - self.last_raw[:, seg]
            turn = (turn + math.pi) % (2 * math.pi) - math.pi
            self.integral[np.abs(turn) > NEW_SEGMENT_JUMP] = 0.0
        if self._keeps_last:
            self.last_raw = raw.copy()
        obs = self._hide(raw)
        action = np.clip(np.asarray(action, dtype=np.float32).reshape(obs.shape[0], -1), -1, 1)
        if self.spec.frame_stack > 1:
            self.frames[:, :-1] = self.frames[:, 1:]
        self.frames[:, -1] = obs
        if self.spec.prev_actions:
            self.actions[:, 1:] = self.actions[:, :-1]
            self.actions[:, 0] = action
        self._integrate(obs, np.ones(obs.shape[0], dtype=bool))

    def _hide(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` as a float32 batch ``(n, 28)``, the hidden entries set to 0 (a copy then)."""
        obs = np.atleast_2d(np.asarray(obs, dtype=np.float32))
        if self._hidden.size:
            obs = obs.copy()
            obs[:, self._hidden] = 0.0
        return obs

    def _integrate(self, obs: np.ndarray, rows: np.ndarray) -> None:
        tau = self.spec.ct_integral_s
        if tau > 0:  # I += dt * (ct - I / tau) [m s]; with a band, only while |ct| < band
            i = self.integral[rows]
            ct = obs[rows, O.CROSS_TRACK].astype(np.float64)
            new = i + self.dt * (ct - i / tau)
            band = self.spec.ct_integral_band_m
            self.integral[rows] = np.where(np.abs(ct) < band, new, i) if band > 0 else new

    def observation(self) -> np.ndarray:
        """The augmented observations ``(n, size)`` (float32)."""
        n = self.frames.shape[0]
        parts = [self.frames.reshape(n, -1), self.actions.reshape(n, -1)]
        if self.spec.ct_integral_s > 0:
            parts.append(self.integral[:, None])
        newest = self.frames[:, -1]  # the latest observation (n, 28), float32
        s, tau = self.spec.fine_cross_track_m, self.spec.ct_integral_s
        if s > 0:
            ct = (self.estimate[:, None] if self.spec.cross_track_observer_s > 0
                  else newest[:, O.CROSS_TRACK:O.CROSS_TRACK + 1].astype(np.float64))
            parts.append(np.arcsinh(ct / s))
            if tau > 0:  # I / T [m] (T = tau: the integral's mean), scaled as the cross-track
                parts.append(np.arcsinh(self.integral[:, None] / (self._integral_scale * s)))
        if self.spec.fine_heading_rad > 0:  # entry 27: the sine of the heading to the segment
            sin = newest[:, O.SEGMENT_DIR.stop - 1:O.SEGMENT_DIR.stop].astype(np.float64)
            parts.append(np.arcsinh(sin / self.spec.fine_heading_rad))
        r0 = self.spec.lookahead_direction_m
        if r0 > 0:  # the first look-ahead point (entries 2-3) over max(|r|, r0) [-]
            r = newest[:, O.LOOKAHEAD.start:O.LOOKAHEAD.start + 2].astype(np.float64)
            parts.append(r / np.maximum(np.hypot(r[:, :1], r[:, 1:]), r0))
        return np.concatenate(parts, axis=1).astype(np.float32)


def _dt(env: gym.Env, repeat: int = 1) -> float:
    """The time between two decisions [s]: the env's control period times ``repeat`` (the
    control steps per decision: ``train.action_repeat``)."""
    return float(env.unwrapped.physics_cfg.sim.control_dt) * repeat


class MemoryObservation(gym.Wrapper):
    """The env with ``spec``'s memory entries after its own observation (one robot); its steps
    are ``repeat`` control steps each when ``env`` is an ``ActionRepeat``."""

    def __init__(self, env: gym.Env, spec: MemorySpec) -> None:
        super().__init__(env)
        repeat = getattr(env, "repeat", 1)  # an ActionRepeat's control steps per decision
        self.features = MemoryFeatures(spec, env.observation_space, env.action_space.shape[0],
                                       _dt(env, repeat))
        self.observation_space = self.features.space

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.features.reset(obs)
        return self.features.observation()[0], info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.features.step(action, obs)
        return self.features.observation()[0], reward, terminated, truncated, info


class MemoryPolicy:
    """A policy that acts on augmented observations (a model trained with ``MemoryObservation``)
    as one that takes the env's own: it builds the entries from the observations it is given
    and the actions it returns. Resets at ``episode_start`` (or ``reset()``)."""

    def __init__(self, inner: Any, spec: MemorySpec, env: gym.Env, repeat: int = 1) -> None:
        self.inner, self.spec = inner, spec
        self.features = MemoryFeatures(spec, env.observation_space, env.action_space.shape[0],
                                       _dt(env, repeat))
        self._last: np.ndarray | None = None  # the actions of the last call; None: a new start

    def reset(self) -> None:
        """A new episode for every robot."""
        self._last = None
        if hasattr(self.inner, "reset"):
            self.inner.reset()

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """As SB3's ``predict``, on the env's observations (one ``(28,)`` or a batch)."""
        obs = np.asarray(observation, dtype=np.float32)
        batch = np.atleast_2d(obs)
        starts = (np.ones(batch.shape[0], dtype=bool) if episode_start is None and self._last
                  is None else np.zeros(batch.shape[0], dtype=bool) if episode_start is None
                  else np.asarray(episode_start, dtype=bool).reshape(-1))
        if self._last is None or self._last.shape[0] != batch.shape[0]:
            self.features.reset(batch)
        else:
            self.features.step(self._last, batch)
            if starts.any():
                self.features.reset(batch, starts)
        aug = self.features.observation()
        action, state = self.inner.predict(aug if obs.ndim > 1 else aug[0], state=state,
                                           episode_start=episode_start,
                                           deterministic=deterministic)
        self._last = np.atleast_2d(np.asarray(action, dtype=np.float32))
        return action, state
