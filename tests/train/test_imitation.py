"""python -m train imitate: DAgger fits a PPO network to the expert; the run folder loads."""

import json

import numpy as np
import torch
from stable_baselines3 import PPO

from train.evaluate import make_env
from train.imitation import ImitateArgs, imitate
from train.policies import load_model


def _tiny(tmp_path, name):
    return ImitateArgs(expert="pursuit", scenarios=("wall-pulse",), rounds=1, expert_episodes=1,
                       episodes=1, epochs_first=5, epochs=2, net_arch=(32, 32), area_scale=None,
                       out=str(tmp_path), name=name, env_kwargs={"area_length": 0.15})


def test_dagger_fits_the_expert_and_writes_a_loadable_deterministic_model(tmp_path):
    run = imitate(_tiny(tmp_path, "a"))
    record = json.loads((run / "model.json").read_text())
    rounds = record["imitation"]["history"]
    assert [r["round"] for r in rounds] == [0, 1]
    assert rounds[1]["samples"] > rounds[0]["samples"]  # round 1 adds the network's states
    for r in rounds:
        assert r["loss"] < r["loss_before"], r  # the fit lowers the error on the data
    assert record["env_kwargs"] == {"area_length": 0.15} and record["algo"] == "ppo"
    env = make_env("wall-pulse", area_length=0.15)
    policy = load_model(run / "model.zip", env)
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs, episode_start=np.array([True]))
    assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
    # the same seed: the same network, bit for bit
    again = imitate(_tiny(tmp_path, "b"))
    p1 = PPO.load(run / "model.zip", device="cpu").policy.state_dict()
    p2 = PPO.load(again / "model.zip", device="cpu").policy.state_dict()
    assert all(torch.equal(p1[k], p2[k]) for k in p1)
    # each round's network is kept, loadable; the last round's is the final model
    r0 = PPO.load(run / "rounds" / "round0.zip", device="cpu").policy.state_dict()
    r1 = PPO.load(run / "rounds" / "round1.zip", device="cpu").policy.state_dict()
    assert all(torch.equal(p1[k], r1[k]) for k in p1)
    assert not all(torch.equal(r0[k], r1[k]) for k in r0)
    assert load_model(run / "rounds" / "round0.zip", env).predict(obs)[0].shape == (2,)


def test_bad_arguments_are_named_before_anything_is_written(tmp_path):
    import pytest

    for bad, name in (({"expert": str(tmp_path / "nosuch.zip")}, "--expert"),
                      ({"rounds": -1}, "--rounds"), ({"net_arch": (0,)}, "--net-arch"),
                      ({"scenarios": ("wall-pulze",)}, "wall-pulze")):
        with pytest.raises(ValueError, match=name):
            imitate(ImitateArgs(out=str(tmp_path / "runs"), name="x", **bad))
    assert not (tmp_path / "runs").exists()


def test_expert_for_labels_a_presets_episodes_with_its_own_expert(tmp_path):
    import pytest

    def round0(name, **kw):
        # the ideal world, where pursuit completes wall-pulse every time (in the calibrated
        # one 4 of 5: docs/REPRODUCTION.md); this test is about which expert labels what
        args = ImitateArgs(**{**_tiny(tmp_path, name).__dict__, "rounds": 0, "expert": "pid",
                              "scenarios": ("wall-pulse", "paper-pulse-floor"),
                              "expert_episodes": 4, "env_kwargs": {"fidelity": "ideal"}, **kw})
        record = json.loads((imitate(args) / "model.json").read_text())
        return record["imitation"]["history"][0]["episodes"]

    # the PID is lost at wall-pulse's first corner, pursuit completes it (docs/TRAINING.md);
    # the floor pulse is the PID's in both runs
    alone = round0("pid")
    mixed = round0("mixed", expert_for={"wall-pulse": "pursuit"})
    assert [e["scenario"] for e in alone] == [e["scenario"] for e in mixed]
    assert {e["scenario"] for e in alone} == {"wall-pulse", "paper-pulse-floor"}
    for a, m in zip(alone, mixed, strict=True):
        if a["scenario"] == "wall-pulse":
            assert (a["reason"], m["reason"]) == ("lost_path", "completed"), (a, m)
        else:
            assert a == m
    with pytest.raises(ValueError, match="--expert-for wall-sawtooth"):
        imitate(ImitateArgs(scenarios=("wall-pulse",), expert_for={"wall-sawtooth": "pid"},
                            out=str(tmp_path / "runs"), name="x"))
