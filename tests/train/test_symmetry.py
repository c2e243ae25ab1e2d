"""``symmetric_policy``: a PPO policy that answers the robot's mirror image with the mirrored
action (train/symmetry.py)."""

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

from train.__main__ import main
from train.algorithms import build_model
from train.memory import MemorySpec
from train.policies import load_policy
from train.recipes import load_hyperparams
from train.symmetry import (
    MirrorRunningMeanStd,
    SymmetricPolicy,
    adopt_statistics,
    mirror_map,
)
from vortex_env.envs import observation as O

#: the env's entries that change sign in the mirror (docs/API.md's observation table, by hand)
ODD = {1, 3, 5, 7, 8, 9, 10, 12, 22, 24, 27}


def test_the_observation_mirror_by_hand():
    assert {i for i, s in enumerate(O.MIRROR_SIGNS) if s < 0} == ODD
    signs, perm = mirror_map(MemorySpec(), 2)
    assert signs == list(O.MIRROR_SIGNS) and perm == list(range(28))
    # two previous actions of two wheels: 28-29 and 30-31 swap; then integral, fine ct, fine
    # integral, fine heading (entries 32-35) change sign
    spec = MemorySpec(prev_actions=2, ct_integral_s=3.0, fine_cross_track_m=5e-4,
                      fine_heading_rad=5e-3)
    signs, perm = mirror_map(spec, 2)
    assert perm[28:] == [29, 28, 31, 30, 32, 33, 34, 35]
    assert signs[28:] == [1, 1, 1, 1, -1, -1, -1, -1]
    # the look-ahead direction's body x stays, its y changes sign (entries 36-37)
    signs, perm = mirror_map(MemorySpec(**{**spec.__dict__, "lookahead_direction_m": 0.01}), 2)
    assert perm[36:] == [36, 37] and signs[36:] == [1, -1]
    # with the throttle: the wheels swap, the throttle stays
    assert mirror_map(MemorySpec(prev_actions=1), 3)[1][28:] == [29, 28, 30]


def test_the_memory_entries_of_a_mirrored_history_are_the_mirrored_entries():
    """``train.memory`` builds the entries of the mirrored observations and actions: they are
    ``mirror_map``'s image of the original's (so the map follows the wrapper's layout)."""
    from gymnasium import spaces

    from train.memory import MemoryFeatures

    spec = MemorySpec(prev_actions=2, ct_integral_s=3.0, fine_cross_track_m=5e-4,
                      fine_heading_rad=5e-3, lookahead_direction_m=2e-3, frame_stack=2)
    space = spaces.Box(-np.inf, np.inf, (28,), dtype=np.float32)
    rng = np.random.default_rng(4)
    obs = rng.normal(0.0, 1e-3, size=(3, 1, 28)).astype(np.float32)
    acts = rng.uniform(-1, 1, size=(2, 1, 2)).astype(np.float32)
    mirror_obs = obs * np.asarray(O.MIRROR_SIGNS, dtype=np.float32)
    built = []
    for o, a in ((obs, acts), (mirror_obs, acts[..., [1, 0]])):
        f = MemoryFeatures(spec, space, n_act=2, dt=0.08)
        f.reset(o[0])
        for k in range(2):
            f.step(a[k], o[k + 1])
        built.append(f.observation()[0])
    signs, perm = mirror_map(spec, 2)
    assert len(signs) == built[0].size == 2 * 28 + 4 + 4 + 2
    assert np.abs(built[0][56:]).max() > 1e-3  # the memory entries are not all zero
    assert np.allclose(built[1], np.asarray(signs) * built[0][perm], atol=1e-6)


def test_the_env_sees_an_offset_to_the_left_and_to_the_right_as_mirror_images():
    """The robot put 2 mm left, then 2 mm right of its first segment's line, turned 0.05 rad
    the same way, on the floor without noise: the local entries are each other's mirror (the
    second step's observation: the motion capture's fix is a control step late)."""
    obs = {}
    for side in (1.0, -1.0):
        env = gym.make("vortex_env:VortexPulse-v0", noise=False)
        env.reset(seed=0)
        robot = env.unwrapped.world.robot
        x, y, yaw = robot.state()[:3]
        n = (-math.sin(yaw), math.cos(yaw))  # the robot starts on the line, facing along it
        robot.place((x + side * 0.002 * n[0], y + side * 0.002 * n[1]), yaw + side * 0.05)
        for _ in range(2):
            obs[side] = env.step(np.zeros(2, dtype=np.float32))[0]
        env.close()
    left, right = obs[1.0], obs[-1.0]
    assert left[O.CROSS_TRACK] == pytest.approx(0.002, abs=2e-4)  # left +, as documented
    for i in (O.CROSS_TRACK, O.SEGMENT_HEADING, O.SEGMENT_DIR.stop - 1, 1):
        assert right[i] == pytest.approx(O.MIRROR_SIGNS[i] * left[i], abs=1e-4), i
    assert right[0] == pytest.approx(left[0], abs=1e-4)  # p_ref's distance ahead: even


def test_mirror_statistics_are_those_of_the_observations_and_their_images():
    rng = np.random.default_rng(0)
    signs, perm = mirror_map(MemorySpec(prev_actions=1), 2)
    x = rng.normal(1.0, 2.0, size=(64, 30))
    rms = MirrorRunningMeanStd(signs, perm, shape=(30,))
    rms.update(x)
    both = np.concatenate([x, x[:, perm] * np.asarray(signs)])
    assert np.allclose(rms.mean, both.mean(0), atol=1e-6)
    assert np.allclose(rms.var, both.var(0), atol=1e-5)
    assert np.abs(rms.mean[sorted(ODD)]).max() < 1e-12  # odd entries: mean 0
    assert rms.mean[28] == pytest.approx(rms.mean[29])  # swapped actions: one statistic
    # from plain statistics: the same mixture
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    plain = RunningMeanStd(shape=(30,))
    plain.update(x)
    mixed = MirrorRunningMeanStd.from_stats(plain, signs, perm)
    assert np.allclose(mixed.mean, rms.mean, atol=1e-4)
    assert np.allclose(mixed.var, rms.var, rtol=1e-3)


@pytest.fixture
def venv():
    v = make_vec_env(lambda: gym.make("vortex_env:VortexSawtooth-v0"), n_envs=1, seed=0)
    yield v
    v.close()


def test_the_policy_answers_a_mirror_image_with_the_mirrored_action(venv):
    model = build_model("ppo", venv, {"symmetric_policy": True, "net_arch": [16]}, seed=0)
    policy = model.policy
    assert isinstance(policy, SymmetricPolicy)
    with th.no_grad():  # the random net is not symmetric; the policy is
        for layer in [*policy.mlp_extractor.policy_net, policy.action_net]:
            if isinstance(layer, th.nn.Linear):
                layer.weight.normal_()
        policy.log_std[:] = th.tensor([-1.0, -2.0])
        z = th.as_tensor(np.random.default_rng(1).normal(size=(6, 28)), dtype=th.float32)
        mz = policy.mirror(z)
        # (SB3's distribution object is the policy's own, set anew by each call: read it first)
        d = policy.get_distribution(z)
        mean, a = d.distribution.mean, d.sample()
        log_prob = d.log_prob(a)
        dm = policy.get_distribution(mz)
        assert mean.abs().mean() > 0.05  # not a trivially zero answer
        assert th.allclose(dm.distribution.mean, mean[:, [1, 0]], atol=1e-5)
        assert th.allclose(dm.log_prob(a[:, [1, 0]]), log_prob, atol=1e-5)
        assert th.allclose(policy.predict_values(mz), policy.predict_values(z), atol=1e-6)
        # on the line, aligned, nothing sideways (every odd entry 0): no steering
        z[:, sorted(ODD)] = 0.0
        mean0 = policy.get_distribution(z).distribution.mean
        assert th.allclose(mean0[:, 0], mean0[:, 1], atol=1e-6)


def test_adopting_mirror_statistics_keeps_a_models_answers():
    model = PPO.load("models/ppo_default.zip", device="cpu")
    with open("models/ppo_default.vecnormalize.pkl", "rb") as f:
        old = pickle.load(f).obs_rms
    signs, perm = mirror_map(MemorySpec(), 2)
    new = MirrorRunningMeanStd.from_stats(old, signs, perm)
    assert np.abs(new.mean - old.mean).max() > 1e-3  # the statistics did change
    x = np.random.default_rng(2).normal(size=(8, 28)) * np.sqrt(old.var) + old.mean

    def mean_action(rms):
        z = (x - rms.mean) / np.sqrt(rms.var + 1e-8)
        with th.no_grad():
            return model.policy.get_distribution(
                th.as_tensor(z, dtype=th.float32)).distribution.mean.numpy()

    before = mean_action(old)
    adopt_statistics(model.policy, old, new)
    assert np.allclose(mean_action(new), before, atol=1e-5)


def test_a_symmetric_run_from_a_model_trains_saves_and_acts_symmetrically(tmp_path):
    hp = tmp_path / "hp.yaml"
    hp.write_text("default:\n  symmetric_policy: true\n  n_envs: 1\n  n_steps: 64\n"
                  "  batch_size: 64\n  n_epochs: 1\n")
    main(["train", "--timesteps", "64", "--hyperparams", str(hp), "--out", str(tmp_path),
          "--name", "sym", "--eval-freq", "0", "--checkpoint-freq", "0", "--no-progress",
          "--scenario", "paper-pulse-floor", "--init-from", "ppo_default"])
    run = tmp_path / "sym"
    with open(run / "model.vecnormalize.pkl", "rb") as f:
        assert isinstance(pickle.load(f).obs_rms, MirrorRunningMeanStd)
    env = gym.make("vortex_env:VortexPulse-v0")
    policy = load_policy(str(run / "model.zip"), env)
    assert isinstance(policy.model.policy, SymmetricPolicy)
    obs, _ = env.reset(seed=3)
    for _ in range(5):
        obs = env.step(policy.predict(obs)[0])[0]
    mirrored = obs * np.asarray(O.MIRROR_SIGNS, dtype=np.float32)
    a, a_m = policy.predict(obs)[0], policy.predict(mirrored)[0]
    assert np.allclose(a_m, a[[1, 0]], atol=1e-5)
    env.close()


@pytest.mark.parametrize("text, algo, match", [
    ("  symmetric_policy: 1\n", "ppo", "symmetric_policy=1 must be true or false"),
    ("  symmetric_policy: true\n", "sac", "symmetric_policy is for --algo ppo"),
    ("  symmetric_policy: true\n  use_sde: true\n", "ppo", "without gSDE"),
])
def test_bad_symmetric_policy_settings_are_named(tmp_path, text, algo, match):
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n" + text)
    with pytest.raises(ValueError, match=match):
        load_hyperparams(algo, path=f)
