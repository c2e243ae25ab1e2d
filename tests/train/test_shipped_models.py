"""The shipped policies load and evaluate right after install, deterministically."""

import json
from pathlib import Path

import pytest

from train.__main__ import main

MODELS = Path(__file__).resolve().parents[2] / "models"


def _world_of(name: str) -> list[str]:
    """The ``--env`` of the world a shipped model was trained in (its record's ``trained_in``):
    the models trained in the ideal world (README's model table) are checked in
    ``fidelity="ideal"``."""
    record = json.loads((MODELS / f"{name}.json").read_text())
    assert record["trained_in"] in ("calibrated", "ideal")
    return ["--env", f"fidelity={record['trained_in']}"]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ppo_default", "ppo_staged_ideal",
                                  "residual_default", "distilled_pid_ppo", "ppo_from_distilled"])
def test_shipped_model_evaluates(tmp_path, name):
    model = MODELS / f"{name}.zip"
    assert model.is_file() and (MODELS / f"{name}.json").is_file()
    assert (MODELS / f"{name}.vecnormalize.pkl").is_file()
    record = json.loads((MODELS / f"{name}.json").read_text())
    assert record["algo"] == ("residual" if "residual" in name else "ppo")
    runs = []
    for d in ("a", "b"):
        main(["evaluate", "--policy", str(model), "--scenario", "paper-sawtooth-ceiling",
              "--episodes", "1", "--out", str(tmp_path / d), "--env", "area_length=0.3",
              *_world_of(name)])
        runs.append(json.loads((tmp_path / d / "results.json").read_text()))
    assert runs[0] == runs[1]  # deterministic evaluation
    metrics = runs[0][0]["metrics"]
    assert runs[0][0]["policy"] == name and metrics["steps"] > 0
    # and they do the job on this small (0.3 x 0.1 m) ceiling sawtooth: the path completed
    # with the paper's Fig. 7 bound, tracking error < 4 mm (SPEC §7), on the scan segments
    # (ppo_default, the main job's, is trained on lines of 20-100 % of the preset's 0.6 m; at
    # 0.2 m it completes seeds 1 and 2 but turns round at a return on seed 0 and ends at the
    # tether's twist limit)
    assert metrics["success"] is True and metrics["termination_reason"] == "completed"
    assert metrics["max_cross_track_scan_mm"] < 4.0


@pytest.mark.slow
def test_shipped_imitation_completes_wall_pulse(tmp_path):
    model = MODELS / "imitation_wall_pulse.zip"
    record = json.loads((MODELS / "imitation_wall_pulse.json").read_text())
    assert record["algo"] == "ppo" and record["imitation"]["expert"] == "pursuit"
    main(["evaluate", "--policy", str(model), "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path), *_world_of("imitation_wall_pulse")])
    rec = json.loads((tmp_path / "results.json").read_text())[0]
    assert rec["metrics"]["success"] is True  # the PID's is False: lost_path at 28.2 s


@pytest.mark.slow
def test_shipped_sac_from_reward_completes_wall_pulse(tmp_path):
    record = json.loads((MODELS / "sac_wall_pulse.json").read_text())
    # the env's reward alone: no imitation, no starting weights
    assert record["algo"] == "sac" and "imitation" not in record
    assert record["args"]["init_from"] is None and record["args"]["resume"] is None
    assert record["hyperparams"]["train_env"]["reward"]["progress"] == 5000.0
    main(["evaluate", "--policy", "sac_wall_pulse", "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path), *_world_of("sac_wall_pulse")])
    m = json.loads((tmp_path / "results.json").read_text())[0]["metrics"]
    # the PID and every PPO from reward: lost_path at the top of the first climb (~35 s)
    assert m["success"] is True and m["termination_reason"] == "completed"
    assert m["episode_time_s"] < 62.0  # pursuit, the hand-written controller: 62-64 s
    assert m["coverage"] >= 0.95  # 1.00; loose all the same: 81 mm RMS off the scan lines


def test_shipped_distillation_says_which_expert_taught_which_preset():
    record = json.loads((MODELS / "distilled_pid_ppo.json").read_text())
    imitation = record["imitation"]
    assert imitation["expert"] == "pid"
    # (models/ppo_staged_ideal.zip, named ppo_default until 2026-12-23)
    assert imitation["expert_for"] == {"wall-sawtooth": "models/ppo_default.zip",
                                       "wall-pulse": "models/ppo_default.zip"}
    assert len(imitation["history"]) == record["round"] + 1 == 13
