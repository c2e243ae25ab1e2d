"""One training run: its SB3 model, envs and callbacks (``train.callbacks``), checkpoints, resume.

The files are written by ``train.run_folder``. A run folder holds ``config.json`` (resolved
arguments and hyperparameters, package versions and hardware), ``command.txt``, ``monitor/``
(episode logs), ``checkpoints/``, ``evaluations.npz`` (SB3's ``EvalCallback`` log),
``best_model.zip`` with ``best_model.vecnormalize.pkl`` and ``best_model.json`` (the model at the
periodic evaluation with the highest mean return, or with ``--best-by success`` the highest
success rate and then return: one episode per preset on the eval env's own seeds, 10,000 +
seed, never those of ``python -m train evaluate``'s default set), and at the end
``model.zip`` with ``model.vecnormalize.pkl`` and ``model.json`` (the run record) beside it. Each
of the two is a loadable model (``--policy runs/<name>/best_model.zip``).
"""

from __future__ import annotations

import json
import math
import shutil
import signal
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from train.algorithms import (
    DEFAULT_MIX,
    OFF_POLICY,
    build_model,
    make_env_fn,
    model_class,
    vec_env_class,
)
from train.policies import RESIDUAL_SCALE, resolve_model
from train.recipes import RANGES as HP_RANGES
from train.recipes import (
    action_repeat,
    hyperparams_section,
    load_hyperparams,
    memory_spec,
    start_mix,
    yaw_jitter_schedule,
)
from train.run_folder import (
    BEST_NAME,
    CHECKPOINT_NAME,
    command_line,
    new_monitor_dir,
    read_config,
    save_checkpoint,
    save_model_files,
    sidecars,
    versions,
    write_commands,
    write_config,
)

#: the periodic evaluation's episode seed is this plus the run's seed: every evaluation round
#: replays the same episode per scenario (disjoint from the training envs' seeds 0..n_envs-1)
EVAL_ENV_SEED = 10_000
#: what picks a run's best model among its periodic evaluations: the highest mean return (SB3's
#: ``EvalCallback``), or the highest success rate, ties broken by mean return
BEST_BY = ("return", "success")

#: the largest --max-minutes [min] (a week)
MAX_MINUTES = 7 * 24 * 60.0


@dataclass
class TrainArgs:
    """Arguments of one training run."""

    algo: str = "ppo"  # one of train.recipes.ALGOS: "ppo", "sac", "residual", "tqc", ...
    timesteps: int = 200_000  # total environment steps
    max_minutes: float | None = None  # also stop after this wall-clock time [min] (None: no limit)
    scenarios: tuple[str, ...] = DEFAULT_MIX  # training mix, drawn at every reset
    n_envs: int | None = None  # parallel envs (default: the hyperparameter file's)
    seed: int = 0  # seed of the model and the envs
    hyperparams: str | None = None  # YAML file (default: train/hyperparams/<algo>.yaml)
    out: str = "runs"  # parent folder of run folders
    name: str | None = None  # run folder name (default: <algo>-<seed>-<time>)
    eval_freq: int = 20_000  # steps between periodic evaluations (0: off)
    eval_episodes: int = 1  # episodes per scenario at each periodic evaluation
    best_by: str = "return"  # what picks best_model: one of BEST_BY ("return": SB3's)
    checkpoint_freq: int = 20_000  # steps between checkpoints (0: off)
    tensorboard: bool = False  # also write TensorBoard logs
    progress_bar: bool = True  # SB3's progress bar on a terminal, else lines on stderr
    resume: str | None = None  # run folder to continue from its last checkpoint
    init_from: str | None = None  # model .zip (or shipped name) whose weights + stats start a run
    torch_threads: int = 1  # torch intra-op threads (1 is ~8x faster for 64x64 MLPs on 2 cores)
    env_kwargs: dict = field(default_factory=dict)  # extra gymnasium.make kwargs

    def validate(self) -> None:
        from train.recipes import ALGOS
        from vortex_env.scenarios import SCENARIOS

        if self.algo not in ALGOS:
            raise ValueError(f"--algo {self.algo!r} is not one of {list(ALGOS)}")
        if self.init_from is not None and self.algo in OFF_POLICY:
            raise ValueError("--init-from is for the on-policy algorithms (ppo, residual, "
                             f"recurrent_ppo), not {self.algo}")
        if self.timesteps < 1:
            raise ValueError(f"--timesteps={self.timesteps} must be >= 1")
        if self.max_minutes is not None and not 0 < self.max_minutes <= MAX_MINUTES:
            raise ValueError(f"--max-minutes={self.max_minutes!r} is out of range; allowed "
                             f"(0, {MAX_MINUTES:g}]")
        for flag, value in (("--seed", self.seed), ("--eval-freq", self.eval_freq),
                            ("--checkpoint-freq", self.checkpoint_freq)):
            if value < 0:
                raise ValueError(f"{flag}={value} is out of range; allowed >= 0")
        if self.best_by not in BEST_BY:
            raise ValueError(f"--best-by {self.best_by!r} is not one of {list(BEST_BY)}")
        lo, hi, _ = HP_RANGES["n_envs"]  # the same range as the hyperparameter file's
        if self.n_envs is not None and not lo <= self.n_envs <= hi:
            raise ValueError(f"--n-envs={self.n_envs} is out of range; allowed [{lo}, {hi}]")
        if self.init_from is not None:
            if self.resume is not None:
                raise ValueError("--init-from and --resume exclude each other: --resume continues "
                                 "a run, --init-from starts a new one from a model's weights")
            if self.algo == "sac":
                raise ValueError("--init-from is for --algo ppo or residual (PPO weights)")
            resolve_model(self.init_from, "--init-from")  # a file or a shipped model's name
        for s in self.scenarios:
            if s not in SCENARIOS:
                from vortex_env.config import unknown_key_error

                raise unknown_key_error("scenario", s, list(SCENARIOS))


def _callbacks(args: TrainArgs, run: Path, hp: dict, venv_norm, progress_lines: bool):
    from stable_baselines3.common.callbacks import CallbackList, EvalCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from train.callbacks import (
        AtomicCheckpoint,
        ProgressLines,
        SaveBestSidecars,
        SuccessFirstEval,
        WallClockLimit,
        YawJitterSchedule,
    )
    from train.experiments.fine_tune import fine_tune_callbacks

    def record(model) -> dict[str, Any]:
        return model_record(args, hp, model)

    ckpt = AtomicCheckpoint(args.checkpoint_freq,
                            lambda model: save_checkpoint(model, run, record(model)))
    first, later = fine_tune_callbacks(hp, venv_norm)  # --init-from from an imitation
    cbs = [*first, ckpt, *later]
    schedule = yaw_jitter_schedule(hp)
    if schedule is not None:  # a lean curriculum of the drawn starts
        cbs.append(YawJitterSchedule(*schedule))
    limit = None
    if args.max_minutes is not None:
        limit = WallClockLimit(60.0 * args.max_minutes)
        cbs.append(limit)
    evaluation = None
    if args.eval_freq:
        fn = make_env_fn(args.scenarios, residual=args.algo == "residual",
                         residual_scale=residual_scale(hp), env_kwargs=args.env_kwargs,
                         cycle=True, episode_seed=EVAL_ENV_SEED + args.seed,
                         memory=memory_spec(hp), repeat=action_repeat(hp))
        eval_env = make_vec_env(fn, n_envs=1, seed=EVAL_ENV_SEED + args.seed)
        if venv_norm is not None:
            eval_env = VecNormalize(eval_env, training=False, norm_reward=False)
            eval_env.obs_rms = venv_norm.obs_rms
        n_envs = venv_norm.num_envs if venv_norm is not None else 1
        cls = SuccessFirstEval if args.best_by == "success" else EvalCallback
        evaluation = cls(eval_env, n_eval_episodes=args.eval_episodes * len(args.scenarios),
                         eval_freq=max(1, args.eval_freq // n_envs), log_path=str(run),
                         best_model_save_path=str(run),
                         callback_on_new_best=SaveBestSidecars(run / BEST_NAME, record),
                         deterministic=True, verbose=0)
        best = run / f"{BEST_NAME}.json"
        if args.resume and best.is_file():  # a resumed run keeps its best so far
            kept = json.loads(best.read_text())
            evaluation.best_mean_reward = kept["best_mean_reward"]
            if isinstance(evaluation, SuccessFirstEval):  # -inf: kept by --best-by return
                evaluation.best_success_rate = kept.get("best_success_rate", -math.inf)
        earlier = run / "evaluations.npz"
        if args.resume and earlier.is_file():  # ... and its learning curve, extended
            with np.load(earlier) as e:
                evaluation.evaluations_timesteps = [int(t) for t in e["timesteps"]]
                evaluation.evaluations_results = [list(r) for r in e["results"]]
                evaluation.evaluations_length = [list(n) for n in e["ep_lengths"]]
                if "successes" in e:  # absent in runs made before info["is_success"]
                    evaluation.evaluations_successes = [[bool(x) for x in s]
                                                        for s in e["successes"]]
        cbs.append(evaluation)
    if progress_lines:  # after the evaluation: a line at its step reports it
        cbs.append(ProgressLines(evaluation))
    return CallbackList(cbs), ckpt, limit


def _mirror_statistics(model: Any, venv: Any, hp: dict, adopt: bool) -> None:
    """A symmetric policy's VecNormalize statistics (``train.symmetry``): new ones, or with
    ``adopt`` those of ``--init-from``'s model made symmetric, its first layers changed to
    match."""
    from train.symmetry import MirrorRunningMeanStd, adopt_statistics, mirror_map

    signs, perm = mirror_map(memory_spec(hp), int(venv.action_space.shape[0]))
    if adopt:
        old = venv.obs_rms
        venv.obs_rms = MirrorRunningMeanStd.from_stats(old, signs, perm)
        adopt_statistics(model.policy, old, venv.obs_rms, venv.epsilon)
    else:
        venv.obs_rms = MirrorRunningMeanStd(signs, perm, shape=venv.observation_space.shape)


def residual_scale(hp: dict) -> float:
    """The residual correction's bound from the hyperparameters (default ``RESIDUAL_SCALE``)."""
    return float(hp.get("residual_scale", RESIDUAL_SCALE))


def model_record(args: TrainArgs, hp: dict, model) -> dict[str, Any]:
    """What a saved model's ``.json`` says about it (``train.policies.load_model`` reads it)."""
    return {"algo": args.algo, "residual": args.algo == "residual",
            "residual_scale": residual_scale(hp), "timesteps": int(model.num_timesteps),
            "seed": args.seed, "scenarios": list(args.scenarios),
            "env_kwargs": dict(args.env_kwargs),  # train --env: the env the model acts in
            "memory": memory_spec(hp).record(),  # the observation's memory entries
            "action_repeat": action_repeat(hp)}  # control steps per decision


def train(args: TrainArgs, argv: list[str] | None = None) -> Path:
    """Train; return the run folder. SIGINT stops cleanly after saving a checkpoint."""
    import torch

    args.validate()
    torch.set_num_threads(max(1, args.torch_threads))
    resume = Path(args.resume) if args.resume else None
    if resume is not None:
        prev = read_config(resume)["args"]
        args = TrainArgs(**{**prev, "scenarios": tuple(prev["scenarios"]),
                            "timesteps": args.timesteps, "resume": str(resume),
                            "max_minutes": args.max_minutes,
                            "progress_bar": args.progress_bar})
        run = resume
    else:
        name = args.name or f"{args.algo}-s{args.seed}-{time.strftime('%Y%m%d-%H%M%S')}"
        run = Path(args.out) / name
        if run.is_dir() and any(run.iterdir()):  # its files would mix with this run's
            raise ValueError(f"run folder {str(run)!r} exists; choose another --name, or "
                             f"--resume it")
    hp = load_hyperparams(args.algo, hyperparams_section(args.scenarios), args.hyperparams)
    if args.tensorboard:
        try:
            import tensorboard  # noqa: F401  (SB3's logger needs it)
        except ImportError as exc:
            raise ValueError("--tensorboard needs the tensorboard package: pip install "
                             "tensorboard") from exc
    made = not run.exists()
    run.mkdir(parents=True, exist_ok=True)  # after the checks: a bad run leaves no folder
    progress = {"learning": False}
    try:
        return _train_in(args, argv, run, resume, hp, progress)
    except Exception:
        if made and not progress["learning"]:  # failed while setting up (a bad --env, a
            shutil.rmtree(run, ignore_errors=True)  # mismatched --init-from): nothing to keep
        raise


def _train_in(args: TrainArgs, argv: list[str] | None, run: Path, resume: Path | None,
              hp: dict[str, Any], progress: dict[str, bool]) -> Path:
    """The body of ``train`` once the run folder exists; ``progress["learning"]`` is set when
    training starts (from then on a failure keeps the folder: checkpoints, logs)."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    n_envs = args.n_envs or int(hp.get("n_envs", 1))
    # the training envs: the hyperparameters' train_env kwargs (e.g. reward weights), overridden
    # by TrainArgs.env_kwargs; evaluation envs get env_kwargs only
    fn = make_env_fn(args.scenarios, residual=args.algo == "residual",
                     residual_scale=residual_scale(hp),
                     env_kwargs={**hp.get("train_env", {}), **args.env_kwargs},
                     area_scale=hp.get("area_scale"), memory=memory_spec(hp),
                     start=start_mix(hp), repeat=action_repeat(hp))
    monitor_dir = new_monitor_dir(run)  # one per session: a resumed run keeps the earlier logs
    venv = make_vec_env(fn, n_envs=n_envs, seed=args.seed, monitor_dir=str(monitor_dir),
                        vec_env_cls=vec_env_class(hp))
    ckpt_model = run / "checkpoints" / f"{CHECKPOINT_NAME}.zip"
    ckpt_norm = run / "checkpoints" / f"{CHECKPOINT_NAME}.vecnormalize.pkl"
    init_model = (resolve_model(args.init_from, "--init-from")
                  if args.init_from and resume is None else None)
    init_norm = sidecars(init_model)[0] if init_model is not None else None
    if resume is not None and ckpt_norm.is_file():  # any algorithm: the run's statistics
        venv = VecNormalize.load(str(ckpt_norm), venv)
    elif args.algo not in OFF_POLICY or hp.get("normalize_reward"):
        if init_norm is not None and init_norm.is_file():  # the model's statistics, updated on
            venv = VecNormalize.load(str(init_norm), venv)  # the new run's envs from there on
            venv.training = True  # ... with this run's return normalisation, not the model's
            venv.norm_reward = bool(hp.get("normalize_reward", True))
            venv.gamma = float(hp.get("gamma", 0.99))
        else:
            venv = VecNormalize(venv, norm_obs=True,
                                norm_reward=bool(hp.get("normalize_reward", True)),
                                gamma=float(hp.get("gamma", 0.99)))
    else:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
    tb = str(run / "tb") if args.tensorboard else None
    if resume is not None and ckpt_model.is_file():
        model = model_class(args.algo).load(str(ckpt_model), env=venv, device="cpu")
    else:
        model = build_model(args.algo, venv, hp, args.seed, tb)
        if init_model is not None:  # weights + optimiser state; hyperparameters: ours
            try:
                model.set_parameters(str(init_model), exact_match=True, device="cpu")
            except (ValueError, RuntimeError, KeyError) as exc:
                raise ValueError(f"--init-from {args.init_from!r} does not fit this run's "
                                 f"observation/action spaces or network: {exc}") from exc
    if hp.get("symmetric_policy") and resume is None:  # statistics of the mirror images too
        _mirror_statistics(model, venv, hp, adopt=init_model is not None)
    commands = write_commands(run, command_line(argv), resumed=resume is not None)
    record = {"args": {**asdict(args), "scenarios": list(args.scenarios)}, "hyperparams": hp,
              "n_envs": n_envs, "versions": versions()}
    if resume is None:  # a resumed run keeps the config it was started with
        write_config(run, record)
    from train.callbacks import progress_bar_draws

    # the progress bar on a terminal; elsewhere (a file, a pipe), where it does not draw, lines
    bar = args.progress_bar and progress_bar_draws()
    callbacks, ckpt, limit = _callbacks(args, run, hp, venv,
                                        progress_lines=args.progress_bar and not bar)
    previous = signal.getsignal(signal.SIGINT)

    def _stop(signum, frame):  # finish the current step, save, return
        ckpt.stop_requested = True

    signal.signal(signal.SIGINT, _stop)
    t0 = time.time()
    try:
        start_steps = model.num_timesteps
        remaining = max(0, args.timesteps - start_steps)
        progress["learning"] = True
        model.learn(total_timesteps=remaining, callback=callbacks,
                    reset_num_timesteps=resume is None, progress_bar=bar)
    finally:
        signal.signal(signal.SIGINT, previous)
    wall = time.time() - t0
    previous_wall = 0.0
    if resume is not None and (run / "model.json").is_file():
        previous_wall = float(json.loads((run / "model.json").read_text()).get("wall_time_s", 0.0))
    save_checkpoint(model, run, model_record(args, hp, model))
    summary = {**model_record(args, hp, model),
               "wall_time_s": wall + previous_wall,  # all sessions of this run
               "fps": (model.num_timesteps - start_steps) / max(wall, 1e-9),  # this session
               "command": commands[0], "resumed_with": commands[1:],
               "interrupted": ckpt.stop_requested,
               "time_limited": limit is not None and limit.reached}  # --max-minutes ended it
    save_model_files(run / "model", model, venv, {**record, **summary})
    venv.close()
    return run
