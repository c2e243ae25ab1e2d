"""Learning curves against wall-clock time, one line per recipe, from run folders.

    python -m train curves --runs ppo=runs/a,runs/b tqc=runs/c --out curves.png

Each recipe's line is the mean evaluation return over its runs (training seeds), shaded from
the lowest to the highest (``train.plots.wallclock_curves``); the PID's level is dashed: its
mean return on the periodic evaluation's episodes of those runs (one per preset of each run's
mix, on the evaluation seed ``10,000 + seed`` of each run).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class CurvesArgs:
    """Arguments of ``python -m train curves``."""

    runs: dict[str, list[str]] = field(default_factory=dict)  # recipe -> run folders
    out: str = "learning_curves.png"  # the PNG written
    pid: bool = True  # draw the PID's level (12 episodes for 3 runs of the 4-preset mix)


def _recipe(text: str) -> tuple[str, list[str]]:
    """``NAME=RUN1,RUN2,...`` -> ``(NAME, [RUN1, RUN2, ...])``; each run folder must have an
    ``evaluations.npz`` (a run with periodic evaluations)."""
    name, sep, rest = text.partition("=")
    runs = [r for r in rest.split(",") if r]
    if not sep or not name or not runs:
        raise argparse.ArgumentTypeError(f"--runs {text!r}: expected NAME=RUN_DIR[,RUN_DIR...]")
    for r in runs:
        if not (Path(r) / "evaluations.npz").is_file():
            raise argparse.ArgumentTypeError(f"--runs {text!r}: {r!r} is not a run folder with "
                                             "periodic evaluations (no evaluations.npz)")
    return name, runs


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``curves`` (defaults: :class:`CurvesArgs`)."""
    d = CurvesArgs()
    p.add_argument("--runs", nargs="+", type=_recipe, required=True, metavar="NAME=RUN,...",
                   help="a recipe's run folders (its training seeds), comma-separated")
    p.add_argument("--out", default=d.out, help="the PNG to write")
    p.add_argument("--no-pid", action="store_true", help="no PID level (saves its episodes)")


def args_from(a: argparse.Namespace) -> CurvesArgs:
    """:class:`CurvesArgs` from the parsed command line."""
    return CurvesArgs(runs=dict(a.runs), out=a.out, pid=not a.no_pid)


def pid_level_of_runs(runs: list[str]) -> float:
    """The PID's mean return on the periodic evaluations' episodes of ``runs`` (each run's mix,
    its evaluation episodes per preset, its evaluation seed)."""
    from train.main_job import pid_level
    from train.training import EVAL_ENV_SEED

    levels, seen = [], set()
    for run in runs:
        a = json.loads((Path(run) / "config.json").read_text())["args"]
        key = (tuple(a["scenarios"]), int(a["seed"]), int(a["eval_episodes"]))
        if key not in seen:
            seen.add(key)
            levels.append(pid_level(key[0], EVAL_ENV_SEED + key[1], key[2]))
    return float(np.mean(levels))


def curves(a: CurvesArgs) -> Path:
    """Draw the curves of ``a.runs`` to ``a.out``; return its path."""
    from train.plots import wallclock_curves

    if not a.runs:
        raise ValueError("--runs names no recipe")
    level = pid_level_of_runs([r for runs in a.runs.values() for r in runs]) if a.pid else None
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    return Path(wallclock_curves(a.runs, level, a.out))
