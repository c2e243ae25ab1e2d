"""Speed benchmarks of the vortex_env simulator (BENCHMARKS.md has the method and the targets).

    python benchmarks/bench_env.py [--json FILE] [--reps N] [--quick]

Prints a table of the figures beside their targets and writes them to ``--json FILE``. Every
figure is the median of ``--reps`` (>= 5) repetitions, and every speed is also given as a ratio
against a reference measured in the same run (CartPole-v1 in the same process, one env for the
vector env): the machine these run on is shared, so absolute steps/s drift with its load while
the ratios stay put. The repetitions of the same-process figures are interleaved (CartPole, then
each vortex case, then again), and a ratio is the median of the per-repetition ratios.

Random actions are drawn from the action space (seeded) before the timed loop; episodes that end
are reset inside it, so resets are part of the steps/s. The whole script runs in about 1-2 min.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # `python benchmarks/bench_env.py` from a checkout: find `train`
    sys.path.insert(0, str(ROOT))

import vortex_env  # noqa: E402,F401  (registers the ids)

SAWTOOTH = "vortex_env:VortexSawtooth-v0"
PULSE = "vortex_env:VortexPulse-v0"
LONG_PATH = 100.0  # area_length of the long-path case [m] (the paper's is 0.6 m)

#: key -> (comparison, target, stretch or None, what)
TARGETS = {
    "ratio_vs_cartpole": (">=", 0.10, 0.25, "VortexSawtooth-v0 steps/s over CartPole-v1's"),
    "ratio_chain_vs_cartpole": (">=", 0.03, None, "the same with tether='chain'"),
    "step_cost_ratio_long_path": ("<=", 1.1, None, "per-step time, 100 m path over 0.6 m"),
    "step_cost_ratio_cylinder": ("<=", 1.3, None,
                                 "per-step time, fuselage-sawtooth over its flat twin"),
    "async2_speedup": (">=", 1.6, None, "2-env AsyncVectorEnv steps/s over one env's"),
    "ppo_fps": (">=", 3000.0, None, "SB3 PPO learning fps [control steps/s], ppo.yaml"),
    "ppo_fps_over_every_step": (">=", 2.0, None,
                                "ppo_fps over ppo_fps_every_step (the recipe before action "
                                "repeat and workers), same run"),
}


# ---------------------------------------------------------------------- same-process stepping
class Stepper:
    """Steps one env with pre-drawn random actions, resetting ended episodes; times chunks."""

    def __init__(self, env: gym.Env, steps: int, seed: int = 0) -> None:
        self.env, self.steps = env, steps
        env.reset(seed=seed)
        env.action_space.seed(seed)
        self.actions = [env.action_space.sample() for _ in range(steps)]
        self.run()  # warm-up: first step checks, caches

    def run(self) -> float:
        """Seconds per step over one chunk of ``steps`` steps."""
        env, step = self.env, self.env.step
        t0 = time.perf_counter()
        for a in self.actions:
            _, _, terminated, truncated, _ = step(a)
            if terminated or truncated:
                env.reset()
        return (time.perf_counter() - t0) / self.steps


def time_resets(env: gym.Env, n: int, options: dict | None = None) -> float:
    """Mean wall time of ``env.reset()`` [ms] over ``n`` resets."""
    env.reset(seed=0, options=options)
    t0 = time.perf_counter()
    for _ in range(n):
        env.reset(options=options)
    return (time.perf_counter() - t0) / n * 1e3


def physics_share(steps: int = 2000) -> dict[str, float]:
    """Where the default env's step goes: us per step in World.step (pymunk + the Python that
    drives it), of which in Chipmunk's cpSpaceStep, and the rest (sensors, task, observation,
    reward, info, gymnasium wrappers)."""
    from vortex_env.physics import robot as robot_mod
    from vortex_env.physics import world as world_mod

    env = gym.make(SAWTOOTH)
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(steps)]
    clock = time.perf_counter
    acc = {"world": 0.0, "chipmunk": 0.0}
    world_step = world_mod.World.step
    c_step = robot_mod.cp.cpSpaceStep

    def timed_world_step(self, *args):
        t = clock()
        world_step(self, *args)
        acc["world"] += clock() - t

    def timed_c_step(space, dt):
        t = clock()
        c_step(space, dt)
        acc["chipmunk"] += clock() - t

    def run() -> float:
        t0 = clock()
        for a in actions:
            _, _, te, tr, _ = env.step(a)
            if te or tr:
                env.reset()
        return clock() - t0

    run()  # warm-up
    total = min(run() for _ in range(3))
    world_mod.World.step = timed_world_step
    try:
        # the C step's own timer wraps cpSpaceStep: the world module looks it up in robot's `cp`
        class _Lib:
            def __getattr__(self, name):
                return timed_c_step if name == "cpSpaceStep" else getattr(robot_mod.cp, name)

        world_mod.cp = _Lib()
        best = None
        for _ in range(3):
            acc["world"] = acc["chipmunk"] = 0.0
            run()
            if best is None or acc["world"] < best[0]:
                best = (acc["world"], acc["chipmunk"])
    finally:
        world_mod.World.step = world_step
        world_mod.cp = robot_mod.cp
    env.close()
    us = 1e6 / steps
    return {"us_per_step": total * us, "physics_us_per_step": best[0] * us,
            "chipmunk_us_per_step": best[1] * us, "rest_us_per_step": (total - best[0]) * us}


# ---------------------------------------------------------------------- vector env and PPO
def async_speedup(reps: int, steps: int, env_id: str = SAWTOOTH) -> dict[str, float]:
    """A 2-env AsyncVectorEnv of ``env_id`` against one env of it, medians over ``reps``.

    ``speedup``: env steps/s of the vector env (2 per vector step; startup and the workers' first
    steps excluded) over one env's, measured alternately in this process; ``us_per_vector_step``
    the wall time of a vector step, ``main_cpu_us_per_vector_step`` the CPU this process spends
    on it (pipes, shared memory, merging the info dicts). CartPole's figures are the floor the
    IPC itself sets: its env step is ~5 us."""
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode="async")
    vec.reset(seed=0)
    vec.action_space.seed(0)
    vactions = [vec.action_space.sample() for _ in range(steps)]
    single = Stepper(gym.make(env_id), steps)
    for a in vactions[:50]:  # warm-up (workers' first steps)
        vec.step(a)
    ratios, vec_sps, one_sps, wall_us, cpu_us = [], [], [], [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        for a in vactions:
            vec.step(a)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        v = 2 * steps / wall
        s = 1.0 / single.run()
        ratios.append(v / s)
        vec_sps.append(v)
        one_sps.append(s)
        wall_us.append(wall / steps * 1e6)
        cpu_us.append(cpu / steps * 1e6)
    vec.close()
    single.env.close()
    med = statistics.median
    return {"speedup": med(ratios), "steps_per_s": med(vec_sps),
            "single_steps_per_s": med(one_sps), "us_per_vector_step": med(wall_us),
            "main_cpu_us_per_vector_step": med(cpu_us)}


def ppo_fps(reps: int, rollouts: int = 1, path: Path | None = None,
            default_threads: bool = True) -> tuple[float, float | None, dict]:
    """Median learning fps of SB3 PPO built as ``train.training.train`` builds it, with the
    hyperparameter file ``path`` (default ``ppo.yaml``): with ``torch.set_num_threads(1)`` (as
    training runs), then (``default_threads``) with torch's default threads. In control steps
    per second: with ``action_repeat`` k, k per decision."""
    import torch
    from ppo_build import build_ppo

    from train.algorithms import DEFAULT_MIX
    from train.recipes import load_hyperparams

    hp = load_hyperparams("ppo", "default", path)
    n_envs = int(hp.get("n_envs", 1))
    model, venv, repeat = build_ppo(hp)
    per_learn = rollouts * int(hp["n_steps"]) * n_envs
    threads = torch.get_num_threads()

    def measure() -> float:
        fps = []
        for _ in range(reps):
            start = model.num_timesteps
            t0 = time.perf_counter()
            model.learn(total_timesteps=per_learn, reset_num_timesteps=False)
            fps.append(repeat * (model.num_timesteps - start) / (time.perf_counter() - t0))
        return statistics.median(fps)

    try:
        torch.set_num_threads(1)
        model.learn(total_timesteps=int(hp["n_steps"]) * n_envs)  # warm-up rollout + update
        one = measure()
        torch.set_num_threads(threads)
        default = measure() if default_threads else None
    finally:
        torch.set_num_threads(threads)
        venv.close()
    return one, default, {"n_envs": n_envs, "vec_env": hp.get("vec_env", "dummy"),
                          "n_steps": int(hp["n_steps"]), "action_repeat": repeat,
                          "steps_per_learn": per_learn, "torch_threads": threads,
                          "scenarios": list(DEFAULT_MIX)}


# ---------------------------------------------------------------------- report
def machine() -> dict:
    """CPU model, cores and package versions."""
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    out = {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
           "numpy": np.__version__, "gymnasium": gym.__version__}
    import pymunk

    out["pymunk"] = pymunk.version
    for mod in ("stable_baselines3", "torch"):
        try:
            out[mod] = __import__(mod).__version__
        except ImportError:
            out[mod] = None
    out["load_average"] = os.getloadavg() if hasattr(os, "getloadavg") else None
    return out


def met(key: str, value: float) -> str:
    op, target, stretch, _ = TARGETS[key]
    ok = value >= target if op == ">=" else value <= target
    if ok and stretch is not None and value >= stretch:
        return "yes (stretch too)"
    return "yes" if ok else "no"


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", metavar="FILE", help="write the figures to FILE")
    ap.add_argument("--reps", type=int, default=7, help="repetitions per figure (>= 5)")
    ap.add_argument("--quick", action="store_true",
                    help="shorter chunks, no PPO (a smoke run; figures are noisier)")
    args = ap.parse_args(argv)
    if args.reps < 5:
        ap.error("--reps must be >= 5 (every figure is a median of >= 5 repetitions)")
    scale = 0.25 if args.quick else 1.0
    t_start = time.perf_counter()

    def n(steps: int) -> int:
        return max(100, int(steps * scale))

    # same-process steps/s: interleaved repetitions, one CartPole reference per repetition
    cases = {
        "cartpole": Stepper(gym.make("CartPole-v1"), n(30000)),
        "sawtooth": Stepper(gym.make(SAWTOOTH), n(3000)),
        "chain": Stepper(gym.make(SAWTOOTH, tether="chain"), n(1500)),
        "pulse": Stepper(gym.make(PULSE), n(3000)),
        "long": Stepper(gym.make(SAWTOOTH, area_length=LONG_PATH), n(3000)),
        # curved surfaces: a cylinder against the same path on a flat panel inclined as the
        # area's centre (110 deg)
        "cylinder": Stepper(gym.make(SAWTOOTH, scenario="fuselage-sawtooth"), n(3000)),
        "cylinder_flat": Stepper(gym.make(SAWTOOTH, scenario="fuselage-sawtooth", surface="flat",
                                          inclination_deg=110.0), n(3000)),
    }
    per_step = {k: [] for k in cases}
    for _ in range(args.reps):
        for key, stepper in cases.items():
            per_step[key].append(stepper.run())

    def ratio(num: str, den: str) -> float:  # median of per-repetition ratios of steps/s
        return statistics.median(per_step[den][i] / per_step[num][i] for i in range(args.reps))

    def sps(key: str) -> float:
        return statistics.median(1.0 / t for t in per_step[key])

    res: dict = {
        "cartpole_steps_per_s": sps("cartpole"),
        "steps_per_s": sps("sawtooth"),
        "ratio_vs_cartpole": ratio("sawtooth", "cartpole"),
        "steps_per_s_chain": sps("chain"),
        "ratio_chain_vs_cartpole": ratio("chain", "cartpole"),
        "steps_per_s_pulse": sps("pulse"),
        "ratio_pulse_vs_cartpole": ratio("pulse", "cartpole"),
        "steps_per_s_long_path": sps("long"),
        # per-step time long over short = short's steps/s over long's
        "step_cost_ratio_long_path": ratio("sawtooth", "long"),
        "steps_per_s_cylinder": sps("cylinder"),
        "steps_per_s_cylinder_flat": sps("cylinder_flat"),
        "step_cost_ratio_cylinder": ratio("cylinder_flat", "cylinder"),
    }
    for stepper in cases.values():
        stepper.env.close()

    # resets
    short, long_ = gym.make(SAWTOOTH), gym.make(SAWTOOTH, area_length=LONG_PATH)
    nr = n(60)
    res["reset_ms"] = statistics.median(time_resets(short, nr) for _ in range(args.reps))
    res["reset_ms_long_path"] = statistics.median(time_resets(long_, nr) for _ in range(args.reps))
    # a reset that changes the scenario re-plans the path (what ScenarioMix does in training)
    opt = {"scenario": "paper-sawtooth-ceiling"}
    nr2 = max(5, nr // 10)
    res["reset_ms_replan"] = statistics.median(
        time_resets(short, nr2, opt) for _ in range(args.reps))
    res["reset_ms_replan_long_path"] = statistics.median(
        time_resets(long_, max(2, nr2 // 5), {**opt, "area_length": LONG_PATH})
        for _ in range(args.reps))
    short.close()
    long_.close()

    res.update(physics_share(n(2000)))

    # 2-env AsyncVectorEnv
    for prefix, env_id, steps in (("async2", SAWTOOTH, n(2000)),
                                  ("async2_cartpole", "CartPole-v1", n(5000))):
        for key, value in async_speedup(args.reps, steps, env_id).items():
            res[f"{prefix}_{key}"] = value

    if not args.quick:
        res["ppo_fps"], res["ppo_fps_torch_default_threads"], res["ppo_setup"] = ppo_fps(5)
        from train.recipes import EVERY_STEP_HYPERPARAMS  # the recipe before action repeat

        res["ppo_fps_every_step"] = ppo_fps(5, path=EVERY_STEP_HYPERPARAMS,
                                            default_threads=False)[0]
        res["ppo_fps_over_every_step"] = res["ppo_fps"] / res["ppo_fps_every_step"]
    res["reps"] = args.reps
    res["wall_time_s"] = time.perf_counter() - t_start
    res["machine"] = machine()
    print_table(res)
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1) + "\n")
        print(f"\nwrote {args.json}")
    return res


def print_table(res: dict) -> None:
    """The figures, their targets and whether each is met."""
    rows = [
        ("cartpole_steps_per_s", "{:,.0f}", None),
        ("steps_per_s", "{:,.0f}", None),
        ("ratio_vs_cartpole", "{:.3f}", "ratio_vs_cartpole"),
        ("steps_per_s_chain", "{:,.0f}", None),
        ("ratio_chain_vs_cartpole", "{:.3f}", "ratio_chain_vs_cartpole"),
        ("steps_per_s_pulse", "{:,.0f}", None),
        ("ratio_pulse_vs_cartpole", "{:.3f}", None),
        ("steps_per_s_long_path", "{:,.0f}", None),
        ("step_cost_ratio_long_path", "{:.3f}", "step_cost_ratio_long_path"),
        ("steps_per_s_cylinder", "{:,.0f}", None),
        ("steps_per_s_cylinder_flat", "{:,.0f}", None),
        ("step_cost_ratio_cylinder", "{:.3f}", "step_cost_ratio_cylinder"),
        ("reset_ms", "{:.2f}", None),
        ("reset_ms_long_path", "{:.2f}", None),
        ("reset_ms_replan", "{:.2f}", None),
        ("reset_ms_replan_long_path", "{:.1f}", None),
        ("us_per_step", "{:.1f}", None),
        ("physics_us_per_step", "{:.1f}", None),
        ("chipmunk_us_per_step", "{:.1f}", None),
        ("rest_us_per_step", "{:.1f}", None),
        ("async2_steps_per_s", "{:,.0f}", None),
        ("async2_single_steps_per_s", "{:,.0f}", None),
        ("async2_us_per_vector_step", "{:.0f}", None),
        ("async2_main_cpu_us_per_vector_step", "{:.0f}", None),
        ("async2_speedup", "{:.2f}", "async2_speedup"),
        ("async2_cartpole_speedup", "{:.2f}", None),
        ("async2_cartpole_us_per_vector_step", "{:.0f}", None),
        ("async2_cartpole_main_cpu_us_per_vector_step", "{:.0f}", None),
        ("ppo_fps", "{:,.0f}", "ppo_fps"),
        ("ppo_fps_torch_default_threads", "{:,.0f}", "ppo_fps"),
        ("ppo_fps_every_step", "{:,.0f}", None),
        ("ppo_fps_over_every_step", "{:.2f}", "ppo_fps_over_every_step"),
    ]
    print(f"{'figure':<44} {'value':>12}  {'target':<16} met")
    print("-" * 80)
    for key, fmt, tkey in rows:
        if key not in res:
            continue
        target, ok = "", ""
        if tkey is not None:
            op, t, stretch, _ = TARGETS[tkey]
            target = f"{op} {t:g}" + (f" ({stretch:g})" if stretch else "")
            ok = met(tkey, res[key])
        print(f"{key:<44} {fmt.format(res[key]):>12}  {target:<16} {ok}")
    m = res["machine"]
    print(f"\n{res['reps']} repetitions, {res['wall_time_s']:.0f} s; {m['cpu']}, {m['cores']} "
          f"cores, load average {m['load_average']}")
    print(f"python {m['python']}, numpy {m['numpy']}, pymunk {m['pymunk']}, gymnasium "
          f"{m['gymnasium']}, stable-baselines3 {m['stable_baselines3']}, torch {m['torch']}")


if __name__ == "__main__":
    main()
