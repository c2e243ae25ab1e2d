"""Ablation of the controller's additions: each switched off alone, on the same seeds.

    python -m train ablation --episodes 2 --out runs/ablation

(``python -m train.ablation ...`` is the same command.)

Prints a markdown table (success rate and worst max cross-track error on scan segments per
scenario) for the shipped controller, each addition off, and the paper's literal loop.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from baselines import ControllerConfig, PIDPolicy
from baselines.tuned import TUNED
from train.argtypes import at_least, module_alias
from train.evaluate import evaluate
from train.policies import paper_loop_config
from vortex_env.config import replace

SCENARIOS = ("paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth")
#: addition name -> the change that switches it off
ABLATIONS = {
    "hold radius": {"hold_radius": 0.0},
    "line-of-sight guidance": {"los_guidance": False},
    "LOS cross-track integral": {"los_integral_band": 0.0},
    "speed filter": {"speed_filter_tau": 0.0},
    "integrator reset / hold at pauses": {"reset_integrator_at_pause": False},
    "segment direction filter (-> Eq. 5)": {"direction_mode": "paper"},
    "velocity feed-forward": {"velocity_feedforward": False},
    "along-track lag control": {"lag_gain": 0.0},
    "gyro D term": {"heading_rate_from_gyro": False},
    "gain scheduling (floor gains everywhere)": {"gain_scheduling": False},
}


def variants() -> dict[str, ControllerConfig]:
    """The controllers compared, by table label: the shipped one, each of :data:`ABLATIONS`
    switched off alone, and the paper's literal loop."""
    out = {"shipped (all additions)": TUNED}
    for name, change in ABLATIONS.items():
        out[f"without {name}"] = replace(TUNED, **change)
    out["paper's loop (no additions)"] = paper_loop_config()
    return out


@dataclass
class AblationArgs:
    """Arguments of ``python -m train ablation``."""

    episodes: int = 2  # seeds per scenario
    seed: int = 0  # first seed
    out: str = "runs/ablation"  # folder for ablation.md and results.json


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``ablation`` (defaults: :class:`AblationArgs`)."""
    d = AblationArgs()
    p.add_argument("--episodes", type=at_least("--episodes", 1), default=d.episodes,
                   help="seeds per scenario")
    p.add_argument("--seed", type=at_least("--seed", 0), default=d.seed, help="first seed")
    p.add_argument("--out", default=d.out, help="folder for ablation.md and results.json")


def args_from(a: argparse.Namespace) -> AblationArgs:
    """:class:`AblationArgs` from the parsed command line."""
    return AblationArgs(episodes=a.episodes, seed=a.seed, out=a.out)


def ablation(a: AblationArgs) -> Path:
    """Run every variant on :data:`SCENARIOS`; print the table and write ``ablation.md`` and
    ``results.json`` to ``a.out``, which is returned."""
    rows, records = [], []
    for label, cfg in variants().items():
        cells = []
        for sc in SCENARIOS:
            recs, _ = evaluate(label, lambda env, c=cfg: PIDPolicy(env, c), sc, a.episodes, a.seed)
            records += recs
            ok = np.mean([r["metrics"]["success"] for r in recs])
            ct = [r["metrics"]["max_cross_track_scan_mm"] for r in recs]
            seen = [c for c in ct if c is not None and np.isfinite(c)]
            worst = f"{max(seen):.2f}" if seen else "—"  # no scan segment reached
            cells.append(f"{ok:.2f} / {worst}")
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
        print(rows[-1], flush=True)
    head = "| controller | " + " | ".join(SCENARIOS) + " |"
    table = "\n".join([head, "|" + "---|" * (len(SCENARIOS) + 1), *rows])
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    note = "Cells: success rate / worst max cross-track error on scan segments [mm].\n\n"
    (out / "ablation.md").write_text(note + table + "\n")
    (out / "results.json").write_text(json.dumps(records, indent=1, default=float))
    print("\n" + table)
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m train.ablation ARGS``: the same command as ``python -m train ablation ARGS``."""
    return module_alias("train.ablation", __doc__.splitlines()[0], add_arguments,
                        lambda ns: ablation(args_from(ns)), argv)


if __name__ == "__main__":
    sys.exit(main())
