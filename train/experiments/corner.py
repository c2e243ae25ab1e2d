"""What a policy does at a path's first turn (docs/WALL_PULSE.md).

    python -m train.experiments.corner --policies pid ppo_default [--scenario wall-pulse]
                                       [--episodes 3] [--seed 1000]

For each policy and seed: one episode from the path's start (``train.evaluate.rollout``), and
from its trace the first turn of p_ref by more than 45°, and how the robot went through it,
measured from the corner point c in the path's frame: how far it moved against the new
direction of travel (on a wall's upward corner: how far it slid down), how far past the corner
along the old direction, the angle between its heading and the new direction ``AFTER`` (3 s)
after the turn (either way round: a sawtooth's return is driven backwards), its mean speed along
the new direction over those 3 s against v_ref (on wall-pulse the next corner comes 5 s after
the first), and how the episode ended. Prints a markdown
table.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

#: a change of p_ref's direction of travel by more than this is a turn [rad]
TURN_ANGLE = math.pi / 4
#: distance along p_ref over which the direction after the turn is taken [m]
OUT_CHORD = 0.02
#: time after the turn at which the heading error and the speed are read [s]
AFTER = 3.0


def _moving_steps(ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The steps of ``ref`` (``(n, 2)`` p_ref positions [m]) in which p_ref moves: their
    indices and their unit directions ``(m, 2)``."""
    steps = np.diff(ref, axis=0)
    length = np.hypot(steps[:, 0], steps[:, 1])
    moving = np.flatnonzero(length > 1e-9)
    return moving, steps[moving] / length[moving, None]


def first_turn(ref: np.ndarray, angle: float = TURN_ANGLE) -> int | None:
    """Index of the first step of ``ref`` (``(n, 2)`` p_ref positions [m]) whose direction of
    travel differs from the first step's by more than ``angle`` [rad]; None if none does.
    Steps where p_ref stands still are skipped."""
    moving, d = _moving_steps(ref)
    if moving.size == 0:
        return None
    turned = np.flatnonzero(np.arccos(np.clip(d @ d[0], -1.0, 1.0)) > angle)
    return int(moving[turned[0]]) if turned.size else None


def _line_angle(yaw: float, d: np.ndarray) -> float:
    """Angle [rad] in [0, pi/2] between heading ``yaw`` [rad] and the line along unit ``d``."""
    a = math.acos(float(np.clip(math.cos(yaw) * d[0] + math.sin(yaw) * d[1], -1.0, 1.0)))
    return min(a, math.pi - a)


def turn_summary(trace: Any, metrics: dict[str, Any]) -> dict[str, Any] | None:
    """How the episode of ``trace`` (a ``train.evaluate.Trace``) and ``metrics`` (its record's)
    went through its first turn; None if p_ref turns nowhere in it. Lengths [m], speeds [m/s],
    angles [rad], times [s] after the turn."""
    t = trace.array("time")
    pos = np.stack([trace.array("x"), trace.array("y")], axis=1)
    ref = np.stack([trace.array("ref_x"), trace.array("ref_y")], axis=1)
    k = first_turn(ref)
    if k is None:
        return None
    c = ref[k]
    _, d = _moving_steps(ref[: k + 1])
    d_in = d[-1]  # the last step p_ref moved before the turn
    far = np.flatnonzero(np.hypot(*(ref[k:] - c).T) >= OUT_CHORD)
    d_out = (ref[k + far[0]] - c) if far.size else ref[-1] - c
    d_out /= np.hypot(*d_out)
    rel = pos[k:] - c
    along_out, along_in = rel @ d_out, rel @ d_in
    j = min(int(np.searchsorted(t, t[k] + AFTER)), len(t) - 1)
    dt = t[j] - t[k]
    return {
        "turn_time_s": float(t[k]),
        "back_m": float(max(0.0, -along_out.min())),
        "overshoot_m": float(max(0.0, along_in.max())),
        "heading_off_rad": _line_angle(float(trace.array("yaw")[j]), d_out),
        "speed_out_m_s": float((along_out[j - k] - along_out[0]) / dt) if dt > 0 else 0.0,
        "v_ref_m_s": float(trace.array("v_ref")[j]),
        "end": metrics["termination_reason"] or "?",
        "end_after_turn_s": float(t[-1] - t[k]),
        "coverage": float(metrics["coverage"]),
    }


def main(argv: Sequence[str] | None = None) -> list[dict[str, Any]]:
    from train.argtypes import scenario
    from train.evaluate import make_env, rollout
    from train.policies import make_policy_factory

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policies", nargs="+", required=True, help="as evaluate's --policy")
    ap.add_argument("--scenario", type=scenario, default="wall-pulse", help="a preset")
    ap.add_argument("--episodes", type=int, default=3, help="seeds per policy (>= 1)")
    ap.add_argument("--seed", type=int, default=1000, help="first seed")
    a = ap.parse_args(argv)
    if a.episodes < 1:
        ap.error(f"--episodes must be >= 1, got {a.episodes}")
    rows = []
    print("| policy | seed | turn at [s] | moved back [mm] | past the corner [mm] | heading off "
          f"the new line {AFTER:.0f} s after [rad] | net speed out / v_ref | end | coverage |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec in a.policies:
        name, factory = make_policy_factory(spec)
        env = make_env(a.scenario)
        policy = factory(env)
        for seed in range(a.seed, a.seed + a.episodes):
            metrics, trace = rollout(env, policy, seed)
            s = turn_summary(trace, metrics)
            if s is None:
                print(f"| {name} | {seed} | no turn | | | | | {metrics['termination_reason']} | |")
                continue
            rows.append({"policy": name, "seed": seed, **s})
            ratio = s["speed_out_m_s"] / s["v_ref_m_s"] if s["v_ref_m_s"] else float("nan")
            print(f"| {name} | {seed} | {s['turn_time_s']:.1f} | {1e3 * s['back_m']:.0f} | "
                  f"{1e3 * s['overshoot_m']:.0f} | {s['heading_off_rad']:.2f} | "
                  f"{ratio:.2f} | {s['end']} {s['end_after_turn_s']:.1f} s after | "
                  f"{s['coverage']:.2f} |")
        env.close()
    return rows


if __name__ == "__main__":
    main()
