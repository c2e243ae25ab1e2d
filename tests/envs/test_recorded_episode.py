"""One recorded episode, replayed and compared bit for bit.

``VortexSawtooth-v0`` reset with seed 3 and driven by the reference PID controller
(``baselines.PIDPolicy``, deterministic) for ``N_STEPS`` steps; the observations, rewards, the
reward terms and a few ``info`` floats are stored in ``tests/data/recorded_episode.npz``. A
refactoring must reproduce them exactly (``np.array_equal``, NaN not expected).

Regenerate the file (``python tests/envs/test_recorded_episode.py``) only for a deliberate
change of behaviour, one that is stated in ``CHANGELOG.md``; never to make a refactoring pass.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import vortex_env  # noqa: F401  (registers the ids)
from baselines import PIDPolicy
from vortex_env.envs.reward import TERMS

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "recorded_episode.npz"
ENV_ID = "vortex_env:VortexSawtooth-v0"
SEED = 3
N_STEPS = 600
#: float ``info`` entries recorded each step
INFO_FLOATS = ("tracking_error", "heading_error", "cross_track_error", "adhesion_force",
               "adhesion_force_measured", "adhesion_ref", "throttle", "normal_force",
               "coverage", "energy", "time", "speed", "yaw")


def record() -> dict[str, np.ndarray]:
    """Run the episode and return its arrays (the keys of the fixture)."""
    env = gym.make(ENV_ID)
    try:
        policy = PIDPolicy(env)
        obs, info = env.reset(seed=SEED)
        observations, rewards, ended = [obs], [], []
        terms = {k: [] for k in TERMS}
        infos = {k: [info[k]] for k in INFO_FLOATS}
        positions = [info["position"]]
        for _ in range(N_STEPS):
            action, _ = policy.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(action)
            observations.append(obs)
            rewards.append(reward)
            ended.append((terminated, truncated))
            for k in TERMS:
                terms[k].append(info["rewards"][k])
            for k in INFO_FLOATS:
                infos[k].append(info[k])
            positions.append(info["position"])
            if terminated or truncated:
                break
    finally:
        env.close()
    out = {"observations": np.array(observations), "rewards": np.array(rewards),
           "ended": np.array(ended), "position": np.array(positions)}
    out.update({f"term_{k}": np.array(v) for k, v in terms.items()})
    out.update({f"info_{k}": np.array(v, dtype=float) for k, v in infos.items()})
    return out


@pytest.fixture(scope="module")
def replay() -> dict[str, np.ndarray]:
    return record()


@pytest.fixture(scope="module")
def recorded() -> dict[str, np.ndarray]:
    with np.load(FIXTURE) as data:
        return {k: data[k] for k in data.files}


def test_the_replay_has_the_recorded_arrays(replay, recorded):
    assert sorted(replay) == sorted(recorded)


def test_the_episode_runs_the_recorded_number_of_steps(replay, recorded):
    assert len(replay["rewards"]) == len(recorded["rewards"])


@pytest.mark.parametrize("key", ["observations", "rewards", "ended", "position"])
def test_the_replay_matches_bit_for_bit(replay, recorded, key):
    assert replay[key].dtype == recorded[key].dtype
    assert np.array_equal(replay[key], recorded[key]), key


@pytest.mark.parametrize("term", TERMS)
def test_each_reward_term_matches_bit_for_bit(replay, recorded, term):
    assert np.array_equal(replay[f"term_{term}"], recorded[f"term_{term}"]), term


@pytest.mark.parametrize("key", INFO_FLOATS)
def test_each_info_float_matches_bit_for_bit(replay, recorded, key):
    assert np.array_equal(replay[f"info_{key}"], recorded[f"info_{key}"]), key


if __name__ == "__main__":  # regenerate: only for a deliberate change stated in CHANGELOG.md
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    arrays = record()
    np.savez_compressed(FIXTURE, **arrays)
    print(f"wrote {FIXTURE}: {len(arrays['rewards'])} steps")
