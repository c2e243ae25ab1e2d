"""``learning_rate_final``: the learning rate falls linearly from ``learning_rate`` to it over
the run's ``--timesteps`` (SB3's ``LinearSchedule``), for every algorithm built from a file."""

import gymnasium as gym
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

from train.__main__ import main
from train.algorithms import build_model
from train.recipes import load_hyperparams


@pytest.fixture
def venv():
    v = make_vec_env(lambda: gym.make("vortex_env:VortexSawtooth-v0"), n_envs=1, seed=0)
    yield v
    v.close()


@pytest.mark.parametrize("algo", ["ppo", "sac", "tqc"])
def test_the_schedule_runs_from_the_learning_rate_to_the_final_one(venv, algo):
    hp = {"learning_rate": 1e-3, "learning_rate_final": 1e-4, "net_arch": [8]}
    model = build_model(algo, venv, hp, seed=0)
    # progress_remaining 1 at the start, 0 at the end: 1e-3, then half-way 5.5e-4, then 1e-4
    assert model.lr_schedule(1.0) == pytest.approx(1e-3)
    assert model.lr_schedule(0.5) == pytest.approx(5.5e-4)
    assert model.lr_schedule(0.0) == pytest.approx(1e-4)
    constant = build_model(algo, venv, {"learning_rate": 1e-3, "net_arch": [8]}, seed=0)
    assert constant.lr_schedule(0.0) == pytest.approx(1e-3)


def test_a_run_ends_at_the_final_learning_rate(tmp_path):
    """The optimiser's step size at the last update of a 128-step run is the final one (SB3
    sets it from the progress left before each update: 0 at the last), saved with the model."""
    for name, extra in (("sched", "  learning_rate_final: 0.0002\n"), ("const", "")):
        hp = tmp_path / f"{name}.yaml"
        hp.write_text("default:\n  n_envs: 1\n  n_steps: 64\n  batch_size: 64\n  n_epochs: 1\n"
                      "  net_arch: [8]\n  learning_rate: 0.001\n" + extra)
        main(["train", "--timesteps", "128", "--hyperparams", str(hp), "--out", str(tmp_path),
              "--name", name, "--eval-freq", "0", "--checkpoint-freq", "0", "--no-progress",
              "--scenario", "paper-sawtooth-ceiling"])
    lr = {n: PPO.load(str(tmp_path / n / "model.zip"), device="cpu")
          .policy.optimizer.param_groups[0]["lr"] for n in ("sched", "const")}
    assert lr["sched"] == pytest.approx(2e-4)
    assert lr["const"] == pytest.approx(1e-3)


@pytest.mark.parametrize("value, match", [
    ("-0.001", r"learning_rate_final=-0.001 is out of range; allowed \[0, 1\]"),
    ("fast", "learning_rate_final='fast' must be a plain number, not a string"),
])
def test_a_bad_final_learning_rate_is_named(tmp_path, value, match):
    f = tmp_path / "hp.yaml"
    f.write_text(f"default:\n  learning_rate_final: {value}\n")
    with pytest.raises(ValueError, match=match):
        load_hyperparams("ppo", path=f)


def test_a_final_learning_rate_needs_the_one_it_starts_from(tmp_path):
    """CrossQ's default rate is not PPO's: the schedule does not guess where it starts."""
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  learning_rate_final: 0.0\n")
    with pytest.raises(ValueError, match="learning_rate_final needs learning_rate"):
        load_hyperparams("crossq", path=f)
