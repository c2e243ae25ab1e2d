"""The steering's dead zone: the yaw rate of the robot driven open-loop at a scan line's speed
with a small difference of its wheel commands (docs/LEVERS.md, the integrator entry).

    python -m train.experiments.dead_zone [--scenario paper-sawtooth-ceiling]
                                          [--seeds 1000 1001 1002] [--ideal-servo]

For each episode seed and each steering difference ``d`` (right minus left wheel command,
fractions of the max wheel speed [-]), the wheels are held at ``v -+ d / 2``, ``v`` the scan
speed ``v_ref / v_max``, from the reset; the yaw rate [rad/s] is the true yaw's change over
``--seconds`` after the fan's spin-up hold, beside the no-slip one ``d v_max / (2 b)``. The
wheels' commands are quantised and their gains differ per episode (``servo``), so on some
episodes a small ``d`` does not turn the robot at all: a dead zone a policy without integral
action cannot steer out of. ``--ideal-servo`` sets the gains' mismatch to 1e-9 (the episode's
random draws unchanged, the gains 1 to 1e-9).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import numpy as np

from train.evaluate import make_env
from vortex_env.envs import observation as O
from vortex_env.scenarios import SCENARIOS

#: steering differences tried by default [-]
DIFFERENCES = (-0.04, -0.02, -0.01, -0.005, 0.005, 0.01, 0.02, 0.04)
#: the episodes' seeds by default: the evaluation's set
SEEDS = (1000, 1001, 1002)
#: ``--ideal-servo``'s gain mismatch: above 0, so that the gains are still drawn (0 skips the
#: draw and shifts every later random number of the episode) [-]
IDEAL_MISMATCH = 1e-9


def yaw_rate(scenario: str, seed: int, difference: float, seconds: float = 4.0,
             env_kwargs: dict | None = None, speed: float | None = None) -> float:
    """The mean true yaw rate [rad/s] over ``seconds`` after the spin-up hold, wheels at
    ``v -+ difference / 2``, ``v`` = ``speed`` [-] (None: the scan speed ``v_ref / v_max``)."""
    env = make_env(scenario, **(env_kwargs or {}))
    try:
        obs, _ = env.reset(seed=seed)
        base = env.unwrapped
        v = (float(obs[O.V_REF]) / base.physics_cfg.robot.max_wheel_speed if speed is None
             else speed)
        action = np.array([v - difference / 2, v + difference / 2], dtype=np.float32)
        hold = base.world.held_steps
        n = int(round(seconds / base.physics_cfg.sim.control_dt))
        yaws = []
        for _ in range(hold + n):
            _, _, terminated, truncated, info = env.step(action)
            yaws.append(info["yaw"])
            if terminated or truncated:
                raise ValueError(f"seed {seed}: the episode ended ({info['termination_reason']}) "
                                 f"before {seconds} s of driving; try fewer --seconds")
        yaw = np.unwrap(np.array(yaws[hold:]))
        return float((yaw[-1] - yaw[0]) / ((len(yaw) - 1) * base.physics_cfg.sim.control_dt))
    finally:
        env.close()


def main(argv: Sequence[str] | None = None) -> None:
    """Print the yaw rate per seed and steering difference."""
    p = argparse.ArgumentParser(prog="python -m train.experiments.dead_zone",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="paper-sawtooth-ceiling", choices=sorted(SCENARIOS),
                   help="scenario preset")
    p.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS), help="episode seeds")
    p.add_argument("--differences", type=float, nargs="+", default=list(DIFFERENCES),
                   help="right minus left wheel command [-]")
    p.add_argument("--seconds", type=float, default=4.0, help="driving time measured [s]")
    p.add_argument("--speed", type=float, default=None,
                   help="the common wheel command [-] (default: the scan speed v_ref / v_max)")
    p.add_argument("--ideal-servo", action="store_true",
                   help="wheel gains 1 (mismatch 1e-9), the rest of the episode unchanged")
    args = p.parse_args(argv)
    if not 0.0 < args.seconds <= 60.0:
        p.error(f"--seconds={args.seconds!r} is out of range; allowed (0, 60]")
    if args.speed is not None and not 0.0 < args.speed <= 0.9:
        p.error(f"--speed={args.speed!r} is out of range; allowed (0, 0.9]")
    kwargs = {"physics": {"servo": {"gain_mismatch": IDEAL_MISMATCH}}} if args.ideal_servo else {}
    env = make_env(args.scenario, **kwargs)
    robot = env.unwrapped.physics_cfg.robot
    env.close()
    speed = "the scan speed" if args.speed is None else f"wheel command {args.speed:g}"
    print(f"yaw rate [rad/s] on {args.scenario} after the hold, {args.seconds:g} s at {speed}; "
          "the no-slip rate in the header")
    print("| seed | " + " | ".join(
        f"{d:+.3f} ({d * robot.max_wheel_speed / (2 * robot.wheel_b):+.4f})"
        for d in args.differences) + " |")
    print("|---|" + "---|" * len(args.differences))
    for seed in args.seeds:
        try:
            rates = [yaw_rate(args.scenario, seed, d, args.seconds, kwargs, args.speed)
                     for d in args.differences]
        except ValueError as exc:
            p.error(str(exc))
        print(f"| {seed} | " + " | ".join(f"{r:+.4f}" for r in rates) + " |")


if __name__ == "__main__":
    main()
