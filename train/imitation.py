"""Imitation by DAgger: a PPO network that acts like another policy, as a loadable model.

``python -m train imitate --expert pursuit --scenario wall-pulse`` fits the mean action of an SB3
PPO ``MlpPolicy`` to the expert's actions (``baselines.PursuitPolicy`` by default; any named
policy or model file works) by least squares on the normalised observation. The first round
runs the expert's own episodes; each later round runs the network's (deterministic) episodes
and labels every state it visits with the expert's action (DAgger: Ross, Gordon & Bagnell 2011),
so that the network learns what to do where its own mistakes take it; the data of all rounds are
kept. The VecNormalize statistics are those of all the data. The result is a run folder like
``python -m train train``'s (``model.zip``, ``model.vecnormalize.pkl``, ``model.json``,
``config.json``, ``command.txt``; and ``rounds/round<k>.*``, the network after each round, loadable
the same way): evaluate it with ``--policy``, or start PPO from it with
``train --init-from`` (the same ``net_arch`` in the hyperparameter file; with
``critic_warmup_steps`` and ``freeze_obs_normalization``, docs/TRAINING.md).

``--expert-for PRESET=POLICY`` (repeatable, an experiment: ``train.experiments.multi_expert``)
labels that preset's episodes with another expert.

Why: on ``wall-pulse`` the maneuver that completes the preset (spin in place at full speed, then
sprint; see ``baselines.pursuit``) is a narrow one that PPO from reward alone does not find.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from train.algorithms import build_model, make_env_fn
from train.experiments.multi_expert import check_expert_for, experts_by_preset
from train.policies import check_policy, make_policy_factory
from train.recipes import EVERY_STEP_HYPERPARAMS, action_repeat, load_hyperparams
from train.run_folder import (
    command_line,
    save_model_files,
    versions,
    write_commands,
    write_config,
)


@dataclass
class ImitateArgs:
    """Arguments of one imitation run."""

    expert: str = "pursuit"  # policy imitated: 'pid', 'pursuit', ..., a shipped name or a file
    expert_for: dict[str, str] = field(default_factory=dict)  # preset -> its own expert
    scenarios: tuple[str, ...] = ("wall-pulse",)  # presets drawn at every reset
    rounds: int = 8  # DAgger rounds after the expert's own episodes
    expert_episodes: int = 8  # round 0: the expert's own episodes
    episodes: int = 6  # the network's episodes per later round
    epochs_first: int = 200  # passes over the data after round 0
    epochs: int = 40  # passes over the data after each later round
    batch_size: int = 256  # samples per gradient step
    learning_rate: float = 1e-3  # Adam's step size for the fit
    net_arch: tuple[int, ...] = (256, 256)  # hidden layers of the policy and value networks
    log_std_init: float = -2.0  # the Gaussian's log-std, for PPO fine-tuning afterwards
    area_scale: tuple[float, float] | None = (0.3, 1.0)  # scan-line length fraction drawn
    seed: int = 0  # seed of the network, the fit's shuffling and the episodes
    hyperparams: str | None = None  # PPO YAML of the model built (default: ppo_every_step.yaml)
    out: str = "runs"  # parent folder of run folders
    name: str | None = None  # run folder name (default: imitate-<expert>-s<seed>-<time>)
    env_kwargs: dict = field(default_factory=dict)  # extra gymnasium.make kwargs

    def validate(self) -> None:
        from vortex_env.scenarios import SCENARIOS

        for name, lo in (("rounds", 0), ("expert_episodes", 1), ("episodes", 1),
                         ("epochs_first", 1), ("epochs", 1), ("batch_size", 1)):
            v = getattr(self, name)
            if not isinstance(v, int) or v < lo:
                raise ValueError(f"--{name.replace('_', '-')}={v!r} must be an int >= {lo}")
        if not self.net_arch or any(not isinstance(n, int) or n < 1 for n in self.net_arch):
            raise ValueError(f"--net-arch={list(self.net_arch)!r} must be layer sizes >= 1")
        if not 0.0 < self.learning_rate <= 1.0:
            raise ValueError(f"learning_rate={self.learning_rate!r}: allowed (0, 1]")
        for s in self.scenarios:
            if s not in SCENARIOS:
                raise ValueError(f"unknown scenario {s!r}; valid: {sorted(SCENARIOS)}")
        check_expert_for(self.expert_for, self.scenarios)
        check_policy(self.expert, "--expert")


def _fit(model, venv, obs: np.ndarray, actions: np.ndarray, epochs: int, batch_size: int,
         lr: float, generator) -> tuple[float, float]:
    """Least-squares fit of the policy's mean action to ``actions``; returns the mean squared
    error on all the data before the fit and in its final epoch."""
    import torch

    venv.obs_rms.mean = obs.mean(axis=0)
    venv.obs_rms.var = obs.var(axis=0)
    venv.obs_rms.count = float(len(obs))
    z = torch.as_tensor(venv.normalize_obs(obs).astype(np.float32))
    y = torch.as_tensor(actions, dtype=torch.float32)
    pol = model.policy
    params = [*pol.mlp_extractor.policy_net.parameters(), *pol.action_net.parameters()]
    opt = torch.optim.Adam(params, lr=lr)

    def mean_action(batch):
        latent = pol.mlp_extractor.forward_actor(pol.extract_features(batch,
                                                                      pol.pi_features_extractor))
        return pol.action_net(latent)

    with torch.no_grad():
        before = float(((mean_action(z) - y) ** 2).mean())
    loss_sum = 0.0
    for _ in range(epochs):
        perm = torch.randperm(len(z), generator=generator)
        loss_sum = 0.0
        for i in range(0, len(z), batch_size):
            idx = perm[i:i + batch_size]
            loss = ((mean_action(z[idx]) - y[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            loss_sum += float(loss.detach()) * len(idx)
    return before, loss_sum / len(z)


def imitate(args: ImitateArgs, argv: list[str] | None = None) -> Path:
    """Run DAgger; write and return the run folder."""
    import torch
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    args.validate()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    generator = torch.Generator().manual_seed(args.seed)
    # the student acts on every control step, as its expert: a file without action repeat
    hp = {**load_hyperparams("ppo", "default", args.hyperparams or EVERY_STEP_HYPERPARAMS),
          "net_arch": list(args.net_arch), "log_std_init": args.log_std_init}
    if action_repeat(hp) != 1:
        raise ValueError(f"--hyperparams {args.hyperparams!r}: action_repeat is not for imitate "
                         "(the student learns its expert's action at every control step)")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    name = args.name or f"imitate-{Path(args.expert).stem}-s{args.seed}-{stamp}"
    run = Path(args.out) / name
    fn = make_env_fn(tuple(args.scenarios), env_kwargs=args.env_kwargs,
                     area_scale=args.area_scale)
    venv = VecNormalize(make_vec_env(fn, n_envs=1, seed=args.seed, vec_env_cls=DummyVecEnv),
                        norm_obs=True, norm_reward=bool(hp.get("normalize_reward", True)),
                        gamma=float(hp.get("gamma", 0.99)))
    model = build_model("ppo", venv, hp, args.seed)
    env = fn()
    # a mismatched model: ValueError, no folder
    default_expert = make_policy_factory(args.expert)[1](env)
    experts = experts_by_preset(args.expert_for, env)
    run.mkdir(parents=True, exist_ok=True)
    data_obs: list[np.ndarray] = []
    data_act: list[np.ndarray] = []

    def episodes(n: int, learner: bool, seed0: int) -> list[dict[str, Any]]:
        outcomes = []
        for k in range(n):
            obs, _ = env.reset(seed=seed0 + k)
            expert = experts.get(env.current, default_expert)  # env: the ScenarioMix
            if hasattr(expert, "reset"):
                expert.reset()
            start = np.ones((1,), dtype=bool)
            while True:
                label, _ = expert.predict(obs, episode_start=start, deterministic=True)
                start = np.zeros((1,), dtype=bool)
                data_obs.append(np.asarray(obs, dtype=np.float64))
                data_act.append(np.asarray(label, dtype=np.float32))
                if learner:
                    action = model.predict(venv.normalize_obs(obs[None]), deterministic=True)[0][0]
                else:
                    action = label
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated:
                    outcomes.append({"scenario": env.current,
                                     "reason": info["termination_reason"] or "truncated",
                                     "time_s": round(float(info["time"]), 2)})
                    break
        return outcomes

    cmd = command_line(argv)
    config = {"args": {**asdict(args), "scenarios": list(args.scenarios)}, "hyperparams": hp,
              "versions": versions()}

    def save(stem: Path, history: list[dict[str, Any]], wall: float) -> None:
        """The network as a loadable model: ``stem``.zip, .vecnormalize.pkl and .json."""
        save_model_files(stem, model, venv, {
            **config, "algo": "ppo", "residual": False, "timesteps": 0, "seed": args.seed,
            "scenarios": list(args.scenarios), "env_kwargs": dict(args.env_kwargs),
            "imitation": {"expert": args.expert, "expert_for": dict(args.expert_for),
                          "history": history}, "wall_time_s": wall, "command": cmd})

    (run / "rounds").mkdir(exist_ok=True)
    t0 = time.time()
    history = []
    for r in range(args.rounds + 1):
        n = args.episodes if r else args.expert_episodes
        outcomes = episodes(n, learner=r > 0, seed0=args.seed * 1000 + 100 * r)
        before, loss = _fit(model, venv, np.array(data_obs), np.array(data_act),
                            args.epochs if r else args.epochs_first, args.batch_size,
                            args.learning_rate, generator)
        done = sum(o["reason"] == "completed" for o in outcomes)
        history.append({"round": r, "episodes": outcomes, "samples": len(data_obs),
                        "loss_before": before, "loss": loss, "completed": done})
        print(f"round {r}: {history[-1]['completed']}/{n} completed "
              f"({'network' if r else 'expert'}), {len(data_obs)} samples, loss {loss:.4f}",
              file=sys.stderr)
        save(run / "rounds" / f"round{r}", history, time.time() - t0)  # to pick a round by
    wall = time.time() - t0
    write_commands(run, cmd)
    write_config(run, config)
    save(run / "model", history, wall)
    venv.close()
    return run
