"""The main job: train PPO on the scenario mix, then compare it with the PID on fixed seeds.

Outputs in ``--out`` (default ``runs/main``): the training run folder, ``results.json``,
``results.csv``, ``comparison.md`` and ``learning_curve.png`` (PPO's evaluation return with the
PID's level on the same evaluation episodes drawn in).
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from train.algorithms import DEFAULT_MIX
from train.evaluate import evaluate, make_env, rollout, write_results
from train.policies import make_policy_factory
from train.report import compare_table, write_csv
from train.training import EVAL_ENV_SEED, TrainArgs, train

#: default budget [decisions]: ppo.yaml acts every 4th control step, so 10,000,000 control
#: steps; ~12 min of training on an idle 2-core machine at ~3,450 decisions/s, ~15 min with
#: another job on the other core (docs/TRAINING.md, "The main job, measured")
FULL_TIMESTEPS = 2_500_000
#: the full job's training also stops after this wall-clock time [min], so that the whole job
#: (training, then ~10-30 s of comparison) stays within 20 minutes on a slower day than the one
#: the budget was measured on; the run record's ``time_limited`` says whether it did
FULL_MAX_MINUTES = 18.0
#: decisions between the full job's periodic evaluations (one episode per preset) and between
#: its checkpoints: 25 points on the learning curve
FULL_EVAL_FREQ = 100_000
QUICK_TIMESTEPS = 4_096
#: seeds of the fixed evaluation set (disjoint from training seeds)
EVAL_SEED = 1000


def pid_level(scenarios: tuple[str, ...], seed: int, episodes: int) -> float:
    """Mean episode return of the PID on ``scenarios`` x seeds ``seed + k``; with the periodic
    evaluation's seed and one episode, the episodes of every point of the learning curve."""
    _, factory = make_policy_factory("pid")
    returns = []
    for sc in scenarios:
        env = make_env(sc)
        pol = factory(env)
        for k in range(episodes):
            metrics, _ = rollout(env, pol, seed + k)
            returns.append(metrics["return"])
        env.close()
    return float(np.mean(returns))


def main_job(*, quick: bool = False, timesteps: int | None = None, out: str = "runs/main",
             seed: int = 0, max_minutes: float | None = FULL_MAX_MINUTES,
             argv: list[str] | None = None) -> Path:
    """Train PPO, evaluate PPO and PID, print and write the comparison. ``max_minutes``: the
    training's wall-clock limit [min] (None: none; ``quick`` has none)."""
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    steps = timesteps or (QUICK_TIMESTEPS if quick else FULL_TIMESTEPS)
    episodes = 1 if quick else 3
    t0 = time.time()
    shutil.rmtree(out_dir / "ppo", ignore_errors=True)  # the main job replaces its last run
    args = TrainArgs(algo="ppo", timesteps=steps, scenarios=DEFAULT_MIX, out=str(out_dir),
                     name="ppo", seed=seed, eval_freq=steps // 2 if quick else FULL_EVAL_FREQ,
                     checkpoint_freq=0 if quick else FULL_EVAL_FREQ, eval_episodes=1,
                     max_minutes=None if quick else max_minutes)
    run = train(args, argv or [])
    train_time = time.time() - t0
    done = json.loads((run / "model.json").read_text())
    limited = (f" (stopped at the {max_minutes:g}-minute limit)" if done.get("time_limited")
               else "")
    print(f"trained PPO for {done['timesteps']} steps in {train_time:.0f} s{limited} -> {run}",
          file=sys.stderr)
    records = []
    for spec in ("pid", str(run / "model.zip")):
        name, factory = make_policy_factory(spec)
        name = "ppo" if spec != "pid" else name
        for sc in DEFAULT_MIX:
            recs, _ = evaluate(name, factory, sc, episodes, EVAL_SEED)
            records += recs
    write_results(records, out_dir)
    write_csv(records, out_dir / "results.csv")
    table = compare_table(records)
    (out_dir / "comparison.md").write_text(table + "\n")
    print(table)
    _learning_curve(run, out_dir, DEFAULT_MIX, args.seed)
    print(f"\nwall time {time.time() - t0:.0f} s; outputs in {out_dir}", file=sys.stderr)
    return out_dir


def _learning_curve(run: Path, out_dir: Path, scenarios: tuple[str, ...], seed: int) -> None:
    log = run / "evaluations.npz"
    if not log.is_file():
        return
    from train.plots import learning_curve

    data = np.load(log)
    level = pid_level(scenarios, EVAL_ENV_SEED + seed, 1)  # the periodic evaluation's episodes
    repeat = json.loads((run / "model.json").read_text()).get("action_repeat", 1)
    path = learning_curve(data["timesteps"] * repeat, data["results"], level,  # control steps
                          out_dir / "learning_curve.png")
    print(f"learning curve: {path}", file=sys.stderr)
