"""A subprocess vector env with several envs per worker process.

SB3's ``SubprocVecEnv`` runs one env per process: a pipe round trip per env per step, which on
two cores costs more than the step itself (docs/TRAINING.md: 2 subprocesses ran at ~1,200 fps
against ~3,000 for 8 envs in one process). Here each of ``n_workers`` processes steps a
``DummyVecEnv`` of its share of the envs, and the main process makes one round trip per
worker per step. Env order, seeds, auto-reset and infos are those of a ``DummyVecEnv`` of all
the envs, so a training run learns the same weights with it as with a ``DummyVecEnv``; only
its speed differs. It is the hyperparameter files' ``vec_env: grouped`` (``ppo.yaml``'s):
on an idle two-core machine the workers step the envs on both cores while the main process
runs the policy (``benchmarks/ppo_settings.py``, docs/LEVERS.md); on a machine
whose cores are busy with other jobs the workers wait for a core, and ``dummy`` is faster.

The workers ignore SIGINT: a Ctrl-C reaches the main process (``train.training`` saves a
checkpoint and stops), which then closes them.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper

#: default number of worker processes (the development machines' cores)
N_WORKERS = 2


#: the commands a worker serves
COMMANDS = ("step", "reset", "get_attr", "set_attr", "env_method", "env_is_wrapped", "render",
            "spaces", "close")


def _worker(remote, parent_remote, fns_wrapper: CloudpickleWrapper) -> None:
    """Serve one ``DummyVecEnv`` of the envs ``fns_wrapper`` makes, command by command."""
    parent_remote.close()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the main process handles a Ctrl-C
    venv = DummyVecEnv(fns_wrapper.var)
    try:
        while True:
            cmd, data = remote.recv()
            if cmd == "step":
                remote.send(venv.step(data))
            elif cmd == "reset":
                seeds, options = data
                venv._seeds, venv._options = list(seeds), list(options)
                obs = venv.reset()
                remote.send((obs, venv.reset_infos))
            elif cmd == "get_attr":
                remote.send(venv.get_attr(*data))
            elif cmd == "set_attr":
                remote.send(venv.set_attr(*data))
            elif cmd == "env_method":
                name, args, kwargs, indices = data
                remote.send(venv.env_method(name, *args, indices=indices, **kwargs))
            elif cmd == "env_is_wrapped":
                remote.send(venv.env_is_wrapped(*data))
            elif cmd == "render":
                remote.send(venv.get_images())
            elif cmd == "spaces":
                remote.send((venv.observation_space, venv.action_space))
            elif cmd == "close":
                venv.close()
                remote.close()
                break
            else:
                raise ValueError(f"worker command {cmd!r} is not one of {list(COMMANDS)}")
    except (EOFError, KeyboardInterrupt):
        venv.close()


class GroupedSubprocVecEnv(VecEnv):
    """``len(env_fns)`` envs in ``n_workers`` processes (default: ``N_WORKERS``, or one per env
    if there are fewer; as equal shares as they divide into, rounded)."""

    def __init__(self, env_fns: Sequence[Callable[[], gym.Env]], n_workers: int | None = None,
                 start_method: str | None = None) -> None:
        n = len(env_fns)
        if n_workers is None:
            n_workers = min(N_WORKERS, n)
        if not 1 <= n_workers <= n:
            raise ValueError(f"n_workers={n_workers} is out of range; allowed [1, {n}] (the "
                             "number of envs)")
        bounds = np.linspace(0, n, n_workers + 1).round().astype(int)
        self._slices = [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:])]
        method = start_method or ("forkserver" if "forkserver" in mp.get_all_start_methods()
                                  else "spawn")
        ctx = mp.get_context(method)
        self.remotes, work_remotes = zip(*[ctx.Pipe() for _ in self._slices])
        self.processes = []
        for sl, work, remote in zip(self._slices, work_remotes, self.remotes):
            p = ctx.Process(target=_worker,
                            args=(work, remote, CloudpickleWrapper(list(env_fns[sl]))),
                            daemon=True)
            p.start()
            self.processes.append(p)
            work.close()
        self.remotes[0].send(("spaces", None))
        obs_space, act_space = self.remotes[0].recv()
        super().__init__(n, obs_space, act_space)
        self.closed = False
        self._actions: np.ndarray | None = None

    def _owners(self, indices) -> list[tuple[int, list[int]]]:
        """``(worker, local indices)`` of the global env ``indices`` (None: all)."""
        wanted = self._get_indices(indices)
        out = []
        for w, sl in enumerate(self._slices):
            local = [i - sl.start for i in wanted if sl.start <= i < sl.stop]
            if local:
                out.append((w, local))
        return out

    def step_async(self, actions: np.ndarray) -> None:
        for remote, sl in zip(self.remotes, self._slices):
            remote.send(("step", actions[sl]))

    def step_wait(self):
        results = [remote.recv() for remote in self.remotes]
        obs, rews, dones, infos = zip(*results)
        return (np.concatenate(obs), np.concatenate(rews), np.concatenate(dones),
                [i for group in infos for i in group])

    def reset(self):
        for remote, sl in zip(self.remotes, self._slices):
            remote.send(("reset", (self._seeds[sl], self._options[sl])))
        results = [remote.recv() for remote in self.remotes]
        self.reset_infos = [i for _, infos in results for i in infos]
        self._reset_seeds()
        self._reset_options()
        return np.concatenate([obs for obs, _ in results])

    def close(self) -> None:
        if self.closed:
            return
        for remote in self.remotes:
            remote.send(("close", None))
        for p in self.processes:
            p.join()
        self.closed = True

    def get_images(self) -> Sequence[np.ndarray | None]:
        for remote in self.remotes:
            remote.send(("render", None))
        return [img for remote in self.remotes for img in remote.recv()]

    def _gather(self, cmd: str, make: Callable[[list[int]], Any], indices) -> list[Any]:
        owners = self._owners(indices)
        for w, local in owners:
            self.remotes[w].send((cmd, make(local)))
        return [v for w, _ in owners for v in self.remotes[w].recv()]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return self._gather("get_attr", lambda local: (attr_name, local), indices)

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        owners = self._owners(indices)
        for w, local in owners:
            self.remotes[w].send(("set_attr", (attr_name, value, local)))
        for w, _ in owners:
            self.remotes[w].recv()

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs
                   ) -> list[Any]:
        return self._gather("env_method",
                            lambda local: (method_name, method_args, method_kwargs, local),
                            indices)

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices=None) -> list[bool]:
        return self._gather("env_is_wrapped", lambda local: (wrapper_class, local), indices)
