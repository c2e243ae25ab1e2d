"""One rollout loop for any policy with ``predict()``, its metrics, and ``results.json`` records.

A record is ``{"policy": str, "scenario": str, "seed": int, "metrics": {...}}`` (the metrics:
docs/API.md).
Episode ``k`` of an evaluation with seed ``S`` is reset with seed ``S + k``; policies act
deterministically, so the same model and seeds give the same table.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import vortex_env  # noqa: F401  (registers the ids)
from train.env_ids import env_id
from vortex_env.envs.reward import TERMS as REWARD_TERMS
from vortex_env.envs.reward import reward_weights

#: seconds at the start excluded from the force-error statistics (the paper's transient) [s]
FORCE_SETTLE_S = 5.0
#: window after reset in which the throttle's first peak is looked for [s]
FIRST_PEAK_WINDOW_S = 2.0

TRACE_KEYS = ("time", "x", "y", "yaw", "ref_x", "ref_y", "heading_error", "speed", "v_ref",
              "scan", "adhesion_force", "adhesion_ref", "throttle", "cross_track_error",
              "tracking_error", "tether_force", "tether_twist", "wheels_lifted", "wheels_sliding")


@dataclass
class Trace:
    """Time series of one episode (one entry per control step, after the step).

    ``data`` maps each of :data:`TRACE_KEYS` to its list of values, in the units of the env's
    ``info``: time [s]; x, y, ref_x, ref_y, cross_track_error, tracking_error [m];
    yaw, heading_error, tether_twist [rad]; speed, v_ref [m/s]; adhesion_force, adhesion_ref,
    tether_force [N]; throttle [0-1]; scan a bool; wheels_lifted, wheels_sliding counts [-].
    """

    data: dict[str, list[float | bool]] = field(
        default_factory=lambda: {k: [] for k in TRACE_KEYS})

    def add(self, info: dict[str, Any]) -> None:
        """Append one step's values, read from the env's ``info`` dict of that step."""
        d = self.data
        d["time"].append(info["time"])
        d["x"].append(float(info["position"][0]))
        d["y"].append(float(info["position"][1]))
        d["yaw"].append(float(info["yaw"]))
        d["ref_x"].append(float(info["reference"][0]))
        d["ref_y"].append(float(info["reference"][1]))
        for k in ("heading_error", "speed", "v_ref", "adhesion_force", "adhesion_ref", "throttle",
                  "cross_track_error", "tracking_error", "tether_force", "tether_twist"):
            d[k].append(float(info[k]))
        d["scan"].append(bool(info["scan"]))
        # (counts; 0, four wheels gripping, where an info dict made by hand has none)
        d["wheels_lifted"].append(int(info.get("wheels_lifted", 0)))
        d["wheels_sliding"].append(int(info.get("wheels_sliding", 0)))

    def array(self, key: str) -> np.ndarray:
        """The time series ``key`` (one of :data:`TRACE_KEYS`) as an array ``(steps,)``."""
        return np.asarray(self.data[key])


def make_env(scenario: str, **kwargs: Any) -> gym.Env:
    """The env of a preset (``train.env_ids.env_id``: its path kind picks the id), with extra
    kwargs."""
    return gym.make(f"vortex_env:{env_id(scenario)}", scenario=scenario, **kwargs)


def rollout(env: gym.Env, policy: Any, seed: int) -> tuple[dict[str, Any], Trace]:
    """Run one episode with ``policy.predict`` (deterministic); return its metrics and trace."""
    weights = reward_weights(env.unwrapped.reward_cfg)  # in REWARD_TERMS' order
    by_term = [0.0] * len(REWARD_TERMS)  # each term's weighted sum over the episode
    obs, info = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        policy.reset()
    trace = Trace()
    start = np.ones((1,), dtype=bool)
    total = 0.0
    reason = None
    truncated = False
    state = None  # a recurrent model's state, passed back to it (others return None)
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start,
                                       deterministic=True)
        start = np.zeros((1,), dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        terms = info["rewards"]
        for i, name in enumerate(REWARD_TERMS):
            by_term[i] += weights[i] * terms[name]
        trace.add(info)
        if terminated or truncated:
            reason = info["termination_reason"]
            break
    return episode_metrics(trace, info, reason, truncated, total,
                           dict(zip(REWARD_TERMS, by_term))), trace


def episode_metrics(trace: Trace, info: dict[str, Any], reason: str | None, truncated: bool,
                    total_reward: float, return_by_term: dict[str, float] | None = None
                    ) -> dict[str, Any]:
    """The ``results.json`` metrics of one episode (SI units, names carry the unit).

    ``return_by_term``: each reward term's share of the return (its weight times its sum over
    the episode), as ``return_<term>``; None where the caller has no rewards (a trace made by
    hand)."""
    t = trace.array("time")
    scan = trace.array("scan").astype(bool)
    ct = trace.array("cross_track_error")
    he = trace.array("heading_error")
    sp = trace.array("speed")
    f, fr = trace.array("adhesion_force"), trace.array("adhesion_ref")
    thr = trace.array("throttle")
    settled = t > FORCE_SETTLE_S
    ef = np.abs(f - fr)[settled] if settled.any() else np.abs(f - fr)
    early = thr[t <= FIRST_PEAK_WINDOW_S]
    lifted = trace.array("wheels_lifted")

    def on_scan(x: np.ndarray, fn: Callable[[np.ndarray], Any]) -> float | None:
        return float(fn(x[scan])) if scan.any() else None

    return {
        "success": reason == "completed",
        "termination_reason": reason or ("truncated" if truncated else None),
        "completion_time_s": float(t[-1]) if reason == "completed" else None,
        "episode_time_s": float(t[-1]),
        "max_cross_track_scan_mm": _mm(on_scan(ct, np.max)),
        "rms_cross_track_scan_mm": _mm(on_scan(ct, lambda x: math.sqrt(float(np.mean(x * x))))),
        "max_cross_track_mm": float(1000 * ct.max()),
        "max_tracking_error_mm": float(1000 * trace.array("tracking_error").max()),
        "max_tracking_error_scan_mm": _mm(on_scan(trace.array("tracking_error"), np.max)),
        "max_abs_heading_scan_rad": on_scan(np.abs(he), np.max),
        "mean_adhesion_ref_N": float(fr.mean()),
        "max_abs_force_error_N": float(ef.max()),
        "p95_abs_force_error_N": float(np.percentile(ef, 95)),
        "mean_throttle": float(thr.mean()),
        "peak_throttle": float(thr.max()),
        "first_peak_throttle": float(early.max()) if early.size else float(thr[0]),
        "mean_speed_scan_mps": on_scan(np.abs(sp), np.mean),
        "coverage": float(info["coverage"]),
        "energy_J": float(info["energy"]),
        "max_abs_tether_twist_rad": float(np.abs(trace.array("tether_twist")).max()),
        "max_tether_force_N": float(trace.array("tether_force").max()),
        # on three wheels (one lifted: a rigid chassis on a curved surface, the paper's Sec. III);
        # any wheel lifted; the mean share of the wheels in sliding friction
        "three_wheel_fraction": float(np.mean(lifted == 1)),
        "wheel_lift_fraction": float(np.mean(lifted >= 1)),
        "sliding_wheel_fraction": float(np.mean(trace.array("wheels_sliding")) / 4.0),
        "return": total_reward,
        **{f"return_{name}": (None if return_by_term is None else float(return_by_term[name]))
           for name in REWARD_TERMS},
        "steps": int(len(t)),
    }


def _mm(x: float | None) -> float | None:
    return None if x is None else 1000.0 * x


def evaluate(policy_name: str, make_policy: Callable[[gym.Env], Any], scenario: str,
             episodes: int, seed: int,
             env_kwargs: dict[str, Any] | None = None, *, keep_traces: bool = False
             ) -> tuple[list[dict[str, Any]], list[Trace]]:
    """Records of ``episodes`` episodes (seeds ``seed .. seed+episodes-1``) of one scenario.

    ``make_policy(env)`` builds the policy for the env.
    """
    if "scenario" in (env_kwargs or {}):
        raise ValueError("--env scenario=...: give the preset with --scenario instead")
    env = make_env(scenario, **(env_kwargs or {}))
    policy = make_policy(env)
    records, traces = [], []
    for k in range(episodes):
        metrics, trace = rollout(env, policy, seed + k)
        records.append({"policy": policy_name, "scenario": scenario, "seed": seed + k,
                        "metrics": metrics})
        if keep_traces:
            traces.append(trace)
    env.close()
    return records, traces


def write_results(records: list[dict[str, Any]], out: str | Path) -> Path:
    """Write ``out/results.json`` (and return its path)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "results.json"
    path.write_text(json.dumps(records, indent=1, default=_json_default))
    return path


def _json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.bool_):
        return bool(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")
