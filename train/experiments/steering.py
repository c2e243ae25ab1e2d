"""How a policy steers on a scan line, and how the robot answers a steering command
(docs/TRAINING.md, "The main job, measured", and docs/WALL_PULSE.md).

    python -m train.experiments.steering --policies pid ppo_default
                                         [--scenario paper-sawtooth-ceiling] [--seed 1000]
                                         [--hold 4]
    python -m train.experiments.steering --policies ppo_default pursuit --scenario wall-pulse
                                         --start-index 1400
    python -m train.experiments.steering --turn wall-pulse --start-index 1400

With ``--policies``: for each policy one episode (``train.evaluate.rollout``'s loop, with the
actions recorded; from trajectory point ``--start-index`` with the env's reset option, the
path's start by default), with and without sensor noise (``noise=False``): how it ended and
after how long [s]. On the scan steps: the RMS
cross-track error [mm], the steering command's spread (the right minus the left wheel command,
a fraction of the max wheel speed: its standard deviation [-]), the spread of the heading
relative to the segment (its sine: the observation's entry 27, std [-]), and the dominant
period of the signed cross-track offset [s] (the peak of its spectrum on the longest scan line);
and where p_ref is: its mean distance ahead of the robot (the observation's entry 0, body x
[mm]) and the share of scan steps on which it is behind the robot (x < 0 [%]), where the
heading error's bearing (entry 8) flips by pi with the sign of the sideways offset.
A policy whose error is a limit cycle of its own feedback keeps it without noise. ``--hold K``
holds each policy's action for K control steps (``train.action_repeat.RepeatPolicy``; a model
trained with an action repeat already holds its own), e.g. the PID at the main job's rate.

With ``--turn SCENARIO``: the robot put at trajectory point ``--start-index`` (the env's reset
option), driven straight for 0.5 s after the fan's spin-up hold (``edf.spinup_hold``), then
held at a steering difference ``d`` (the wheels at ``forward -+ d / 2``) for ``--seconds``,
noise off: its yaw change [rad] and how far it moved
along its heading [mm], for d from 0.005 to 2 (the full left-back, right-forward spin). A turn
that only starts past some ``d`` is a dead band that exploration has to cross. ``--lean RAD``
places the robot that much to the left of its segment's heading first (the probe sets the
pose itself; the env's ``start_yaw_jitter`` draws such offsets at random): facing up a wall,
how much a lean into the turn lets the same command turn it.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from vortex_env.envs import observation as O

#: steering differences of the turn probe [-] (right minus left wheel command)
TURN_DIFFS = (0.005, 0.02, 0.1, 0.5, 1.0, 1.5, 2.0)
#: straight driving before the probe's steering starts, after the spin-up hold [s]
STRAIGHT_S = 0.5


def dominant_period(signal: np.ndarray, dt: float) -> float | None:
    """The period [s] of the largest non-zero frequency in ``signal``'s spectrum (its mean
    removed), sampled every ``dt`` [s]; None for fewer than 8 samples."""
    x = np.asarray(signal, dtype=float)
    if x.size < 8:
        return None
    power = np.abs(np.fft.rfft(x - x.mean())) ** 2
    freq = np.fft.rfftfreq(x.size, dt)
    k = 1 + int(np.argmax(power[1:]))
    return float(1.0 / freq[k])


def _longest_run(mask: np.ndarray) -> slice:
    """The longest stretch of True in ``mask`` (an empty slice if none)."""
    best, start, best_slice = 0, None, slice(0, 0)
    for i, m in enumerate(np.append(mask, False)):
        if m and start is None:
            start = i
        elif not m and start is not None:
            if i - start > best:
                best, best_slice = i - start, slice(start, i)
            start = None
    return best_slice


def steering_stats(policy_spec: str, scenario: str, seed: int, noise: bool = True,
                   start_index: int = 0, hold: int = 1) -> dict[str, Any]:
    """One episode of ``policy_spec`` (a ``train.policies`` spec; its actions held for ``hold``
    control steps) on ``scenario`` from trajectory point ``start_index``: how it ended, its
    length [s], the scan steps' RMS cross-track [mm], steering spread [-], heading spread [-],
    dominant period [s], p_ref's mean distance ahead [mm] and share of steps behind [%]."""
    from train.action_repeat import RepeatPolicy, check_repeat
    from train.evaluate import make_env
    from train.policies import load_policy

    env = make_env(scenario, noise=noise)
    policy = load_policy(policy_spec, env)
    if check_repeat(hold, "--hold") > 1:
        policy = RepeatPolicy(policy, hold)
    if hasattr(policy, "reset"):
        policy.reset()
    obs, info = env.reset(seed=seed, options={"start_index": start_index} if start_index else None)
    t0 = float(info["time"])
    start, state = np.ones((1,), dtype=bool), None
    rows = []  # (scan, signed offset [m], steering [-], sin heading [-], true error [m],
    #          p_ref ahead [m]: the observation the action was chosen on)
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros((1,), dtype=bool)
        a = np.clip(np.asarray(action, dtype=float).reshape(-1), -1.0, 1.0)
        ahead = float(obs[O.P_REF.start])
        obs, _, terminated, truncated, info = env.step(action)
        rows.append((bool(info["scan"]), float(obs[O.CROSS_TRACK]), a[1] - a[0],
                     float(obs[O.SEGMENT_DIR.stop - 1]), float(info["cross_track_error"]),
                     ahead))
        if terminated or truncated:
            break
    r = np.array(rows)
    scan = r[:, 0] > 0.5
    line = _longest_run(scan)
    dt = float(env.unwrapped.physics_cfg.sim.control_dt)
    return {"policy": policy_spec, "noise": noise, "end": info["termination_reason"] or "truncated",
            "length_s": float(info["time"]) - t0,
            "rms_mm": 1e3 * math.sqrt(float(np.mean(r[scan, 4] ** 2))) if scan.any() else None,
            "steer_std": float(np.std(r[scan, 2])) if scan.any() else None,
            "heading_std": float(np.std(r[scan, 3])) if scan.any() else None,
            "period_s": dominant_period(r[line, 1], dt),
            "ahead_mm": 1e3 * float(np.mean(r[scan, 5])) if scan.any() else None,
            "behind_pct": 100.0 * float(np.mean(r[scan, 5] < 0)) if scan.any() else None}


def turn_response(scenario: str, start_index: int, forward: float, diff: float,
                  seconds: float, lean: float = 0.0) -> dict[str, float]:
    """The robot at trajectory point ``start_index`` of ``scenario`` (noise off), its heading
    turned ``lean`` [rad] to the left (counter-clockwise) of the start's, driven at
    ``forward`` [-] through the fan's spin-up hold and ``STRAIGHT_S`` more, then at
    ``forward -+ diff / 2`` for ``seconds`` [s]: its yaw change [rad] and its displacement
    along its initial heading [mm] in that time."""
    from train.evaluate import make_env

    env = make_env(scenario, noise=False)
    _, info = env.reset(seed=0, options={"start_index": start_index})
    if lean:
        robot = env.unwrapped.world.robot
        x, y, yaw = robot.state()[:3]
        robot.place((x, y), yaw + lean)  # at rest, as the reset left it
    cfg = env.unwrapped.physics_cfg
    dt = float(cfg.sim.control_dt)
    straight = np.array([forward, forward], dtype=np.float32)
    turn = np.clip(np.array([forward - diff / 2, forward + diff / 2], dtype=np.float32), -1, 1)
    for _ in range(round((cfg.edf.spinup_hold + STRAIGHT_S) / dt)):
        info = env.step(straight)[4]
    yaw0, p0 = info["yaw"], np.asarray(info["position"], dtype=float)
    for _ in range(round(seconds / dt)):
        _, _, terminated, truncated, info = env.step(turn)
        if terminated or truncated:
            break
    moved = np.asarray(info["position"], dtype=float) - p0
    return {"diff": diff, "yaw_change_rad": float(info["yaw"] - yaw0),
            "moved_along_heading_mm": 1e3 * float(moved @ [math.cos(yaw0), math.sin(yaw0)])}


def _fmt(x: Any, spec: str) -> str:
    return "—" if x is None else format(x, spec)


def main(argv: Sequence[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="python -m train.experiments.steering",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--policies", nargs="+", help="policies: 'pid', a shipped model, a file")
    p.add_argument("--scenario", default="paper-sawtooth-ceiling", help="preset (--policies)")
    p.add_argument("--seed", type=int, default=1000, help="episode seed (--policies)")
    p.add_argument("--hold", type=int, default=1,
                   help="hold each action for this many control steps, in [1, 8] (--policies)")
    p.add_argument("--turn", metavar="SCENARIO", help="the turn probe on this preset")
    p.add_argument("--start-index", type=int, default=0,
                   help="trajectory point the episodes start at (0: the path's start)")
    p.add_argument("--forward", type=float, default=0.33,
                   help="mean wheel command, a fraction of the max wheel speed (--turn)")
    p.add_argument("--seconds", type=float, default=1.5, help="steering time [s] (--turn)")
    p.add_argument("--lean", type=float, default=0.0,
                   help="start heading offset to the left [rad], in [-1.5, 1.5] (--turn)")
    args = p.parse_args(argv)
    if not args.policies and not args.turn:
        p.error("give --policies or --turn")
    if not -1.0 <= args.forward <= 1.0:
        p.error(f"--forward={args.forward} is out of range; allowed [-1, 1]")
    if not 0.0 < args.seconds <= 60.0:
        p.error(f"--seconds={args.seconds} is out of range; allowed (0, 60]")
    if not -1.5 <= args.lean <= 1.5:
        p.error(f"--lean={args.lean} is out of range; allowed [-1.5, 1.5]")
    if not 1 <= args.hold <= 8:
        p.error(f"--hold={args.hold} is out of range; allowed an integer in [1, 8]")
    if args.policies:
        print("| policy | noise | end | after [s] | RMS ct on scan [mm] | steering std [-] | "
              "sin heading std [-] | ct period [s] | p_ref ahead [mm] | p_ref behind [%] |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for spec in args.policies:
            for noise in (True, False):
                s = steering_stats(spec, args.scenario, args.seed, noise, args.start_index,
                                   args.hold)
                print(f"| {spec} | {'on' if noise else 'off'} | {s['end']} | "
                      f"{s['length_s']:.1f} | "
                      f"{_fmt(s['rms_mm'], '.3f')} | {_fmt(s['steer_std'], '.3f')} | "
                      f"{_fmt(s['heading_std'], '.4f')} | {_fmt(s['period_s'], '.2f')} | "
                      f"{_fmt(s['ahead_mm'], '.2f')} | {_fmt(s['behind_pct'], '.0f')} |")
    if args.turn:
        print(f"\n{args.turn}, from trajectory point {args.start_index}, leaning {args.lean:g} "
              f"rad, wheels at {args.forward:g} -+ d/2 for {args.seconds:g} s (noise off):\n")
        print("| d [-] | yaw change [rad] | moved along the heading [mm] |")
        print("|---|---|---|")
        for d in TURN_DIFFS:
            t = turn_response(args.turn, args.start_index, args.forward, d, args.seconds,
                              args.lean)
            print(f"| {d:g} | {t['yaw_change_rad']:.3f} | {t['moved_along_heading_mm']:.0f} |")


if __name__ == "__main__":
    main()
