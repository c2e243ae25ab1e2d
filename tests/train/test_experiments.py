"""The experiments (``train.experiments``), each through the command that reaches it: the
``pid+pursuit`` named policy, ``imitate --expert-for`` and the fine-tuning hyperparameters
``critic_warmup_steps`` / ``freeze_obs_normalization`` of ``train --init-from``."""

import argparse
import json
import pickle
from pathlib import Path

import numpy as np
import pytest

from train.__main__ import main
from train.imitation import ImitateArgs, imitate

# ------------------------------------------------------------------------------ pid+pursuit


def test_pid_pursuit_is_a_named_policy():
    from baselines import PIDPursuitPolicy
    from train.evaluate import make_env
    from train.policies import BUILTIN_POLICIES, make_policy_factory

    assert "pid+pursuit" in BUILTIN_POLICIES
    name, factory = make_policy_factory("pid+pursuit")
    assert name == "pid+pursuit" and isinstance(factory(make_env("wall-pulse")), PIDPursuitPolicy)


# ------------------------------------------------------------------------------ --expert-for


@pytest.fixture(scope="module")
def round0(tmp_path_factory):
    """Round 0 (the experts' own episodes) on wall-pulse and the floor pulse: with the PID
    alone, and with pursuit as wall-pulse's expert. The ideal world, where pursuit completes
    wall-pulse every time (in the calibrated one 4 of 5: docs/REPRODUCTION.md)."""
    out = tmp_path_factory.mktemp("expert_for")

    def run(name: str, **kw) -> list[dict]:
        args = ImitateArgs(expert="pid", scenarios=("wall-pulse", "paper-pulse-floor"), rounds=0,
                           expert_episodes=4, episodes=1, epochs_first=5, epochs=2,
                           net_arch=(32, 32), area_scale=None, out=str(out), name=name,
                           env_kwargs={"fidelity": "ideal"}, **kw)
        record = json.loads((imitate(args) / "model.json").read_text())
        return record["imitation"]["history"][0]["episodes"]

    alone, mixed = run("pid"), run("mixed", expert_for={"wall-pulse": "pursuit"})
    assert [e["scenario"] for e in alone] == [e["scenario"] for e in mixed]
    assert {e["scenario"] for e in alone} == {"wall-pulse", "paper-pulse-floor"}
    return alone, mixed


@pytest.mark.slow
def test_expert_for_labels_its_presets_episodes_with_its_own_expert(round0):
    # the PID is lost at wall-pulse's first corner, pursuit completes it (docs/TRAINING.md)
    for a, m in zip(*round0, strict=True):
        if a["scenario"] == "wall-pulse":
            assert (a["reason"], m["reason"]) == ("lost_path", "completed"), (a, m)


@pytest.mark.slow
def test_the_other_presets_keep_the_default_expert(round0):
    for a, m in zip(*round0, strict=True):
        if a["scenario"] != "wall-pulse":
            assert a == m


def test_an_expert_for_preset_outside_the_scenarios_is_named(tmp_path):
    with pytest.raises(ValueError, match="--expert-for wall-sawtooth"):
        imitate(ImitateArgs(scenarios=("wall-pulse",), expert_for={"wall-sawtooth": "pid"},
                            out=str(tmp_path / "runs"), name="x"))
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize("text, words", [("wall-pulse", "expected PRESET=POLICY"),
                                         ("wall-pulze=pid", "did you mean 'wall-pulse'")])
def test_a_bad_expert_for_argument_is_a_usage_error(text, words):
    from train.experiments.multi_expert import expert_for_arg

    with pytest.raises(argparse.ArgumentTypeError, match=words):
        expert_for_arg(text)


# ------------------------------------------------------------------------------ fine-tuning


@pytest.fixture(scope="module")
def fine_tuned(tmp_path_factory, tiny_hp_text):
    """A PPO model (``a``, 64 steps) and 128-step runs started from it: with a critic warm-up
    of 128 steps (two updates inside it), of 64 (one inside, one after), and with the
    observation statistics frozen (``f``, checkpoints every 64 steps)."""
    out = tmp_path_factory.mktemp("fine_tune")
    tiny = out / "tiny.yaml"
    tiny.write_text(tiny_hp_text["ppo"])
    base = ["--algo", "ppo", "--out", str(out), "--eval-freq", "0", "--checkpoint-freq", "0",
            "--no-progress", "--scenario", "paper-pulse-floor"]
    main(["train", *base, "--hyperparams", str(tiny), "--name", "a", "--timesteps", "64"])
    src = out / "a" / "model.zip"
    for name, key, extra in (("w128", "critic_warmup_steps: 128", []),
                             ("w64", "critic_warmup_steps: 64", []),
                             ("f", "freeze_obs_normalization: true",
                              ["--checkpoint-freq", "64"])):
        hp = out / f"{name}.yaml"
        hp.write_text(tiny_hp_text["ppo"] + f"  {key}\n")
        main(["train", *base, "--hyperparams", str(hp), "--name", name, "--timesteps", "128",
              "--init-from", str(src), *extra])
    return out


def _weights(run: Path) -> dict:
    from stable_baselines3 import PPO

    return PPO.load(run / "model.zip", device="cpu").policy.state_dict()


def _moved(out: Path, run: str, prefix: str) -> float:
    """How far the parameters whose names start with ``prefix`` moved from model ``a``'s."""
    w, a = _weights(out / run), _weights(out / "a")
    return max(float((w[k] - a[k]).abs().max()) for k in a if k.startswith(prefix))


def _norm(path: Path):
    return pickle.loads(path.read_bytes())


ACTOR = ("mlp_extractor.policy_net", "action_net", "log_std")


@pytest.mark.slow
@pytest.mark.parametrize("actor", ACTOR)
def test_critic_warmup_freezes_the_actor_for_its_steps(fine_tuned, actor):
    assert _moved(fine_tuned, "w128", actor) == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("actor", ACTOR)
def test_critic_warmup_releases_the_actor_after_its_steps(fine_tuned, actor):
    assert _moved(fine_tuned, "w64", actor) > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("critic", ["mlp_extractor.value_net", "value_net"])
def test_critic_warmup_trains_the_value_function(fine_tuned, critic):
    assert _moved(fine_tuned, "w128", critic) > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("saved", ["model.vecnormalize.pkl", "checkpoints/last.vecnormalize.pkl"])
def test_frozen_observation_statistics_are_the_models_bit_for_bit(fine_tuned, saved):
    # a precise imitation does not survive its inputs' scaling drifting
    kept = _norm(fine_tuned / "f" / saved)
    model = _norm(fine_tuned / "a" / "model.vecnormalize.pkl")
    assert np.array_equal(kept.obs_rms.mean, model.obs_rms.mean)
    assert np.array_equal(kept.obs_rms.var, model.obs_rms.var)
    assert kept.obs_rms.count == model.obs_rms.count


@pytest.mark.slow
def test_frozen_observation_statistics_still_update_the_return_statistics(fine_tuned):
    kept = _norm(fine_tuned / "f" / "model.vecnormalize.pkl")
    assert kept.ret_rms.count > _norm(fine_tuned / "a" / "model.vecnormalize.pkl").ret_rms.count


@pytest.mark.slow
def test_without_freezing_the_observation_statistics_update(fine_tuned):
    moved = _norm(fine_tuned / "w64" / "model.vecnormalize.pkl")
    model = _norm(fine_tuned / "a" / "model.vecnormalize.pkl")
    assert not np.array_equal(moved.obs_rms.mean, model.obs_rms.mean)


@pytest.mark.parametrize("algo, steps", [("sac", 64), ("ppo", 0)])  # SAC has no such phase
def test_a_critic_warmup_the_algorithm_cannot_have_is_a_usage_error(tmp_path, tiny_hp_text, algo,
                                                                    steps):
    bad = tmp_path / "bad.yaml"
    bad.write_text(tiny_hp_text[algo] + f"  critic_warmup_steps: {steps}\n")
    with pytest.raises(SystemExit):
        main(["train", "--algo", algo, "--hyperparams", str(bad), "--out", str(tmp_path),
              "--name", "z", "--no-progress"])
    assert not (tmp_path / "z").exists()
