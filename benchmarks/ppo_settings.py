"""PPO training throughput under other settings than ``train/hyperparams/ppo_every_step.yaml``'s
(``today``: PPO deciding on every control step, as the main job's recipe did until 2026-12-23;
``action_repeat_4_grouped_2x8`` has ``ppo.yaml``'s throughput settings: a decision per 4
control steps, 16 envs x 256 decisions in two worker processes).

    python benchmarks/ppo_settings.py [--rounds 2] [--steps-per-run 3] [--json FILE]

Each setting trains PPO as ``train.training`` builds it (the four-preset mix, one torch thread
outside the update), in a fresh process, for ``--steps-per-run`` rollout-and-update iterations
after one of warm-up; the settings run in turn, ``--rounds`` times (interleaved, so that a
change in the machine's load touches every setting alike). Per setting it prints the median
over rounds of: the wall fps (control steps per second: with ``action_repeat`` k, k per
decision, the decisions per second are printed beside); the main process's CPU fps (steps per
CPU-second of the process that steps the envs, runs the policy and updates it: on a shared
machine this moves less than the wall fps); the worker processes' CPU seconds (``grouped``);
the rollout and update seconds per iteration; and the wall and CPU ratios to ``today``
(medians of the per-round ratios).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # `python benchmarks/ppo_settings.py` from a checkout
    sys.path.insert(0, str(ROOT))

#: name -> (hyperparameter overrides, torch threads in the update, grouped workers or 0)
SETTINGS: dict[str, tuple[dict, int, int]] = {
    "today": ({}, 1, 0),
    "update_2_threads": ({}, 2, 0),
    "16_envs": ({"n_envs": 16, "n_steps": 256}, 1, 0),
    "batch_2048": ({"batch_size": 2048}, 1, 0),
    "16_envs_batch_2048": ({"n_envs": 16, "n_steps": 256, "batch_size": 2048}, 1, 0),
    "grouped_2x4": ({}, 1, 2),
    "grouped_2x8_batch_2048": ({"n_envs": 16, "n_steps": 256, "batch_size": 2048}, 1, 2),
    # train/hyperparams/ppo.yaml: a decision per 4 control steps
    "action_repeat_4": ({"action_repeat": 4, "gamma": 0.98}, 1, 0),
    # action repeat with the envs in two worker processes: 8 envs of 512 decisions, and 16 of
    # 256 (ppo.yaml's)
    "action_repeat_4_grouped_2x4": ({"action_repeat": 4, "gamma": 0.98}, 1, 2),
    "action_repeat_4_grouped_2x8": ({"action_repeat": 4, "gamma": 0.98, "n_envs": 16,
                                     "n_steps": 256}, 1, 2),
}


def _proc_cpu(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` so far (Linux ``/proc``)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_one(name: str, iterations: int) -> dict:
    """Measure setting ``name`` in this process (see the module docstring)."""
    import torch
    from ppo_build import build_ppo

    from train.recipes import EVERY_STEP_HYPERPARAMS, load_hyperparams
    from train.vec_envs import GroupedSubprocVecEnv

    over, threads, workers = SETTINGS[name]
    hp = {**load_hyperparams("ppo", path=EVERY_STEP_HYPERPARAMS), **over}
    torch.set_num_threads(1)
    if workers:
        model, venv, repeat = build_ppo(hp, GroupedSubprocVecEnv, {"n_workers": workers})
    else:
        model, venv, repeat = build_ppo(hp)  # repeat: control steps per decision
    acc = {"rollout": 0.0, "update": 0.0}
    collect, update = model.collect_rollouts, model.train

    def timed_collect(*args, **kwargs):
        t = time.perf_counter()
        out = collect(*args, **kwargs)
        acc["rollout"] += time.perf_counter() - t
        return out

    def timed_update():
        torch.set_num_threads(threads)
        t = time.perf_counter()
        update()
        acc["update"] += time.perf_counter() - t
        torch.set_num_threads(1)

    model.collect_rollouts, model.train = timed_collect, timed_update
    per = hp["n_steps"] * hp["n_envs"]
    model.learn(per)  # warm-up iteration
    acc.update(rollout=0.0, update=0.0)
    pids = [p.pid for p in getattr(venv.venv, "processes", [])]
    cpu0, w0 = time.process_time(), sum(_proc_cpu(p) for p in pids)
    t0 = time.perf_counter()
    model.learn(iterations * per, reset_num_timesteps=False)
    wall = time.perf_counter() - t0
    cpu, workers_cpu = time.process_time() - cpu0, sum(_proc_cpu(p) for p in pids) - w0
    venv.close()
    steps = iterations * per * repeat  # control steps (env steps of the unwrapped env)
    return {"setting": name, "fps": steps / wall, "cpu_fps_main": steps / cpu,
            "decisions_per_s": steps / repeat / wall,
            "cpu_s_workers_per_1k_steps": 1000 * workers_cpu / steps,
            "rollout_s_per_iter": acc["rollout"] / iterations,
            "update_s_per_iter": acc["update"] / iterations, "steps_per_iter": per}


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=2, help="interleaved rounds (>= 1)")
    ap.add_argument("--steps-per-run", type=int, default=3,
                    help="timed rollout-and-update iterations per run (>= 1)")
    ap.add_argument("--settings", nargs="+", default=list(SETTINGS), choices=list(SETTINGS))
    ap.add_argument("--json", metavar="FILE", help="write the figures to FILE")
    ap.add_argument("--one", choices=list(SETTINGS), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.rounds < 1 or a.steps_per_run < 1:
        ap.error("--rounds and --steps-per-run must be >= 1")
    if a.one:
        print(json.dumps(run_one(a.one, a.steps_per_run)))
        return {}
    if "today" not in a.settings:
        a.settings.insert(0, "today")
    runs: dict[str, list[dict]] = {s: [] for s in a.settings}
    for _ in range(a.rounds):
        for s in a.settings:
            out = subprocess.run([sys.executable, __file__, "--one", s, "--steps-per-run",
                                  str(a.steps_per_run)], check=True, capture_output=True,
                                 text=True).stdout
            runs[s].append(json.loads(out.strip().splitlines()[-1]))
    med = statistics.median
    res = {}
    for s, rs in runs.items():
        res[s] = {k: med(r[k] for r in rs) for k in rs[0] if k != "setting"}
        res[s]["fps_ratio"] = med(r["fps"] / t["fps"] for r, t in zip(rs, runs["today"]))
        res[s]["cpu_fps_ratio"] = med(r["cpu_fps_main"] / t["cpu_fps_main"]
                                      for r, t in zip(rs, runs["today"]))
    print(f"{'setting':<24} {'fps':>7} {'ratio':>6} {'decisions/s':>11} {'cpu fps':>8} "
          f"{'ratio':>6} {'worker cpu s/1k':>15} {'rollout s':>9} {'update s':>8}")
    for s, r in res.items():
        print(f"{s:<24} {r['fps']:>7,.0f} {r['fps_ratio']:>6.2f} {r['decisions_per_s']:>11,.0f} "
              f"{r['cpu_fps_main']:>8,.0f} "
              f"{r['cpu_fps_ratio']:>6.2f} {r['cpu_s_workers_per_1k_steps']:>15.2f} "
              f"{r['rollout_s_per_iter']:>9.2f} {r['update_s_per_iter']:>8.2f}")
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    print(f"\n{a.rounds} rounds; load average {load}")
    if a.json:
        Path(a.json).write_text(json.dumps({"settings": res, "rounds": a.rounds,
                                            "load_average": load}, indent=1) + "\n")
    return res


if __name__ == "__main__":
    main()
