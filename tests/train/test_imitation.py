"""python -m train imitate: DAgger fits a PPO network to the expert; the run folder loads."""

import json

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO

from train.evaluate import make_env
from train.imitation import ImitateArgs, imitate
from train.policies import load_model


def _tiny(out, name):
    return ImitateArgs(expert="pursuit", scenarios=("wall-pulse",), rounds=1, expert_episodes=1,
                       episodes=1, epochs_first=5, epochs=2, net_arch=(32, 32), area_scale=None,
                       out=str(out), name=name, env_kwargs={"area_length": 0.15})


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two runs of the same tiny imitation (the same seed)."""
    out = tmp_path_factory.mktemp("imitate")
    return imitate(_tiny(out, "a")), imitate(_tiny(out, "b"))


def _history(run) -> list[dict]:
    return json.loads((run / "model.json").read_text())["imitation"]["history"]


def _weights(path) -> dict:
    return PPO.load(path, device="cpu").policy.state_dict()


@pytest.mark.slow
def test_each_round_adds_the_networks_states_to_the_data(runs):
    rounds = _history(runs[0])
    assert [r["round"] for r in rounds] == [0, 1]
    assert rounds[1]["samples"] > rounds[0]["samples"]


@pytest.mark.slow
def test_each_fit_lowers_the_error_on_the_data(runs):
    for r in _history(runs[0]):
        assert r["loss"] < r["loss_before"], r


@pytest.mark.slow
def test_the_record_says_ppo_and_the_env_kwargs(runs):
    record = json.loads((runs[0] / "model.json").read_text())
    assert record["env_kwargs"] == {"area_length": 0.15} and record["algo"] == "ppo"


@pytest.mark.slow
def test_the_model_loads_and_acts_in_the_action_range(runs):
    env = make_env("wall-pulse", area_length=0.15)
    obs, _ = env.reset(seed=0)
    action, _ = load_model(runs[0] / "model.zip", env).predict(obs, episode_start=np.array([True]))
    assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)


@pytest.mark.slow
def test_the_same_seed_gives_the_same_network_bit_for_bit(runs):
    p1, p2 = (_weights(run / "model.zip") for run in runs)
    assert all(torch.equal(p1[k], p2[k]) for k in p1)


@pytest.mark.slow
def test_each_rounds_network_is_kept_and_the_last_is_the_final_model(runs):
    final = _weights(runs[0] / "model.zip")
    r0, r1 = (_weights(runs[0] / "rounds" / f"round{k}.zip") for k in (0, 1))
    assert all(torch.equal(final[k], r1[k]) for k in final)
    assert not all(torch.equal(r0[k], r1[k]) for k in r0)


@pytest.mark.slow
def test_a_rounds_network_loads_like_the_final_model(runs):
    env = make_env("wall-pulse", area_length=0.15)
    obs, _ = env.reset(seed=0)
    assert load_model(runs[0] / "rounds" / "round0.zip", env).predict(obs)[0].shape == (2,)


@pytest.mark.parametrize("bad, name", [({"expert": "nosuch.zip"}, "--expert"),
                                       ({"rounds": -1}, "--rounds"),
                                       ({"net_arch": (0,)}, "--net-arch"),
                                       ({"scenarios": ("wall-pulze",)}, "wall-pulze")])
def test_bad_arguments_are_named_before_anything_is_written(tmp_path, bad, name):
    with pytest.raises(ValueError, match=name):
        imitate(ImitateArgs(out=str(tmp_path / "runs"), name="x", **bad))
    assert not (tmp_path / "runs").exists()


def test_a_hyperparameter_file_with_action_repeat_is_refused(tmp_path):
    from train.recipes import HYPERPARAMS_DIR

    main_recipe = str(HYPERPARAMS_DIR / "ppo.yaml")  # a decision every 4th control step
    with pytest.raises(ValueError, match="action_repeat is not for imitate"):
        imitate(ImitateArgs(out=str(tmp_path / "runs"), name="x", hyperparams=main_recipe))
    assert not (tmp_path / "runs").exists()
