"""TQC, CrossQ and recurrent PPO (``train.extra_algos``): each trains a few hundred steps by the
same command as PPO, saves, loads as its own class and predicts the same actions as the saved
model read back independently; the recurrent one carries its state across ``predict`` calls."""

import json
import pickle

import numpy as np
import pytest

from train.__main__ import build_parser, main
from train.evaluate import make_env, rollout
from train.extra_algos import model_class
from train.policies import load_model
from train.recipes import load_hyperparams

TINY = {
    "tqc": """default:
  n_envs: 1
  buffer_size: 1000
  learning_starts: 64
  batch_size: 32
  net_arch: [16, 16]
  qf_net_arch: [16, 16]
  n_quantiles: 5
  top_quantiles_to_drop_per_net: 1
""",
    "crossq": """default:
  n_envs: 1
  buffer_size: 1000
  learning_starts: 64
  batch_size: 32
  policy_delay: 1
  net_arch: [16, 16]
  qf_net_arch: [16, 16]
""",
    "recurrent_ppo": """default:
  n_envs: 2
  n_steps: 64
  batch_size: 64
  n_epochs: 1
  net_arch: [16, 16]
  lstm_hidden_size: 8
""",
}


def _train(tmp_path, algo: str, timesteps: int = 256):
    hp = tmp_path / f"{algo}.yaml"
    hp.write_text(TINY[algo])
    main(["train", "--algo", algo, "--timesteps", str(timesteps), "--hyperparams", str(hp),
          "--out", str(tmp_path), "--name", algo, "--eval-freq", "0", "--checkpoint-freq", "0",
          "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
    return tmp_path / algo


def test_train_help_lists_the_new_algorithms():
    text = build_parser()._subparsers._group_actions[0].choices["train"].format_help()
    for algo in ("ppo", "sac", "residual", "tqc", "crossq", "recurrent_ppo"):
        assert algo in text


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["tqc", "crossq", "recurrent_ppo"])
def test_new_algorithm_trains_saves_loads_and_predicts_the_same_actions(tmp_path, algo):
    run = _train(tmp_path, algo)
    record = json.loads((run / "model.json").read_text())
    assert record["algo"] == algo and record["timesteps"] >= 256
    env = make_env("paper-sawtooth-ceiling")
    policy = load_model(run / "model.zip", env)
    assert type(policy.model) is model_class(algo)
    # the saved model read back without train.policies: the class's own load and VecNormalize's
    # own normalisation
    direct = model_class(algo).load(str(run / "model.zip"), device="cpu")
    with (run / "model.vecnormalize.pkl").open("rb") as f:
        vn = pickle.load(f)
    obs = []
    o, _ = env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(8):
        obs.append(o)
        o, *_ = env.step(env.action_space.sample())
    batch = np.array(obs)
    starts = np.ones(len(batch), dtype=bool)
    a_loaded, _ = policy.predict(batch, episode_start=starts)
    a_direct, _ = direct.predict(vn.normalize_obs(batch), episode_start=starts,
                                 deterministic=True)
    np.testing.assert_array_equal(a_loaded, a_direct)
    assert a_loaded.shape == (8, 2) and np.abs(a_loaded).max() <= 1.0


@pytest.mark.slow
def test_recurrent_ppo_carries_its_state_across_predict_calls(tmp_path):
    run = _train(tmp_path, "recurrent_ppo", 128)
    env = make_env("paper-sawtooth-ceiling")
    policy = load_model(run / "model.zip", env)
    obs, _ = env.reset(seed=0)
    a0, s0 = policy.predict(obs, episode_start=np.array([True]))
    assert s0 is not None  # (hidden, cell) of the LSTM
    a1, s1 = policy.predict(obs, state=s0, episode_start=np.array([False]))
    assert not np.array_equal(a0, a1)  # the same observation, another state: another action
    assert not np.array_equal(s0[0], s1[0])
    a2, _ = policy.predict(obs, state=s1, episode_start=np.array([True]))  # a new episode
    np.testing.assert_array_equal(a2, a0)
    # the evaluation loop passes the state back: its episode is that of a loop that does
    short = make_env("paper-sawtooth-ceiling", area_length=0.05)
    metrics, trace = rollout(short, policy, seed=3)
    obs, _ = short.reset(seed=3)
    state, start, xs = None, np.array([True]), []
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start)
        start = np.array([False])
        obs, _, terminated, truncated, info = short.step(action)
        xs.append(info["position"][0])
        if terminated or truncated:
            break
    np.testing.assert_array_equal(trace.array("x"), np.array(xs))


@pytest.mark.parametrize("algo", ["tqc", "crossq"])
def test_off_policy_models_refuse_init_from(tmp_path, algo):
    from train.training import TrainArgs

    model = tmp_path / "m.zip"
    model.write_bytes(b"")
    with pytest.raises(ValueError, match=f"--init-from is for the on-policy .*not {algo}"):
        TrainArgs(algo=algo, init_from=str(model)).validate()


@pytest.mark.parametrize("algo, text, match", [
    ("tqc", "n_quantiles: 5\n  top_quantiles_to_drop_per_net: 5",
     r"top_quantiles_to_drop_per_net=5 is out of range; allowed \[0, n_quantiles - 1\] = "
     r"\[0, 4\]"),
    ("recurrent_ppo", "lstm_hidden_size: 0", "lstm_hidden_size=0 must be an integer >= 1"),
    ("tqc", "policy_delay: 2", "policy_delay"),  # CrossQ's key, not TQC's
])
def test_the_new_algorithms_hyperparameters_are_checked(tmp_path, algo, text, match):
    f = tmp_path / "hp.yaml"
    f.write_text(f"default:\n  {text}\n")
    with pytest.raises(ValueError, match=match):
        load_hyperparams(algo, path=f)


def test_shipped_files_of_the_new_algorithms_are_sized_for_two_cores():
    """Small networks and update ratios (fps measured in docs/TRAINING.md): a check that the
    files are what the documentation measured, not a default that runs at ~25 steps/s."""
    for algo in ("tqc", "crossq"):
        hp = load_hyperparams(algo)
        assert max(hp["net_arch"]) <= 64 and max(hp["qf_net_arch"]) <= 128
        assert hp["batch_size"] <= 128
        assert hp["gradient_steps"] / (hp["train_freq"] * hp["n_envs"]) <= 1 / 8
    hp = load_hyperparams("recurrent_ppo")
    assert hp["lstm_hidden_size"] <= 64 and hp["policy"] == "MlpLstmPolicy"
