"""``train.vec_envs.GroupedSubprocVecEnv``: several envs per worker process give the episodes
of one ``DummyVecEnv`` of all the envs, step for step (seeds, auto-reset, infos, attributes)."""

import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

from train.algorithms import DEFAULT_MIX, make_env_fn
from train.vec_envs import GroupedSubprocVecEnv


def test_grouped_workers_step_like_one_dummy_vec_env():
    fn = make_env_fn(DEFAULT_MIX, env_kwargs={"area_length": 0.05})
    one = make_vec_env(fn, n_envs=5, seed=3, vec_env_cls=DummyVecEnv)
    grouped = make_vec_env(fn, n_envs=5, seed=3, vec_env_cls=GroupedSubprocVecEnv,
                           vec_env_kwargs={"n_workers": 2})
    try:
        assert grouped._slices == [slice(0, 2), slice(2, 5)]  # 5 envs: 2 + 3 (rounded)
        np.testing.assert_array_equal(one.reset(), grouped.reset())
        rng = np.random.default_rng(0)
        ended = 0
        for _ in range(400):
            action = rng.uniform(-1, 1, (5, 2)).astype(np.float32)
            a, b = one.step(action), grouped.step(action)
            for x, y in zip(a[:3], b[:3]):  # observations, rewards, dones
                np.testing.assert_array_equal(x, y)
            for ia, ib in zip(a[3], b[3]):
                if "terminal_observation" in ia:
                    np.testing.assert_array_equal(ia["terminal_observation"],
                                                  ib["terminal_observation"])
            ended += int(a[2].sum())
        assert ended > 0  # the auto-reset was exercised
        assert grouped.get_attr("current") == one.get_attr("current")
        assert grouped.env_is_wrapped(Monitor) == [True] * 5
        assert grouped.get_attr("current", indices=[1, 3]) == one.get_attr("current", [1, 3])
    finally:
        grouped.close()
        one.close()


def test_more_workers_than_envs_is_an_error():
    fn = make_env_fn(("paper-sawtooth-ceiling",))
    with pytest.raises(ValueError, match=r"n_workers=3 is out of range; allowed \[1, 2\]"):
        GroupedSubprocVecEnv([fn, fn], n_workers=3)


def test_grouped_is_a_vec_env_choice_with_one_worker_per_env_at_most():
    from train.algorithms import vec_env_class

    assert vec_env_class({"vec_env": "grouped"}) is GroupedSubprocVecEnv
    assert vec_env_class({}) is DummyVecEnv
    fn = make_env_fn(("paper-sawtooth-ceiling",), env_kwargs={"area_length": 0.05})
    venv = GroupedSubprocVecEnv([fn])  # default: two workers, but one env has one
    try:
        assert len(venv.processes) == 1
        assert venv.reset().shape == (1, *venv.observation_space.shape)
    finally:
        venv.close()


def test_a_ctrl_c_in_a_worker_leaves_it_stepping():
    # a Ctrl-C reaches the whole process group: the main process saves and closes the workers
    import os
    import signal
    import time

    fn = make_env_fn(("paper-sawtooth-ceiling",), env_kwargs={"area_length": 0.05})
    venv = GroupedSubprocVecEnv([fn, fn])
    try:
        venv.reset()
        for p in venv.processes:
            os.kill(p.pid, signal.SIGINT)
        time.sleep(0.2)
        obs, *_ = venv.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, *venv.observation_space.shape)
        assert all(p.is_alive() for p in venv.processes)
    finally:
        venv.close()
