"""Ablation of the controller's additions: each switched off alone, on the same seeds.

    python -m train.ablation --episodes 2 --out runs/ablation

Prints a markdown table (success rate and worst max cross-track error on scan segments per
scenario) for the shipped controller, each addition off, and the paper's literal loop.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from baselines import ControllerConfig, PIDPolicy
from baselines.tuned import TUNED
from train.argtypes import at_least
from train.evaluate import evaluate
from train.policies import paper_loop_config
from vortex_env.config import replace

SCENARIOS = ("paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth")
#: addition name -> the change that switches it off
ABLATIONS = {
    "hold radius": {"hold_radius": 0.0},
    "line-of-sight guidance": {"los_guidance": False},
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


def main(argv: list[str] | None = None) -> None:
    """Run every variant on :data:`SCENARIOS`; print the table and write ``ablation.md`` and
    ``results.json`` to ``--out``. ``argv`` defaults to ``sys.argv[1:]``."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=at_least("--episodes", 1), default=2,
                   help="seeds per scenario")
    p.add_argument("--seed", type=at_least("--seed", 0), default=0, help="first seed")
    p.add_argument("--out", default="runs/ablation")
    a = p.parse_args(argv)
    if a.episodes < 1:
        p.error(f"--episodes={a.episodes} must be >= 1")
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


if __name__ == "__main__":
    main()
