"""``python -m train``: train PPO and compare it with the paper's PID, and the subcommands.

    python -m train                       # the main job: train PPO on the mix, compare with PID
    python -m train --quick               # the whole pipeline in about a minute
    python -m train train --algo residual --timesteps 200000
    python -m train evaluate --policy pid --scenario paper-sawtooth-ceiling --episodes 5
    python -m train compare --policies pid ppo_default --episodes 3   # a shipped model by name
    python -m train imitate --expert pursuit --scenario wall-pulse   # DAgger into a PPO network
    python -m train calibrate             # identify the world's unknowns on Fig. 7
    python -m train sweep --grid tiny     # a YAML grid of cells and trials on Ray
    python -m train tune-pid --write      # re-tune the PID gains (baselines/tuned.py)
    python -m train ablation              # the PID with each of its additions off
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from train.algorithms import DEFAULT_MIX
from train.argtypes import DefaultsHelpFormatter, at_least, positive_float
from train.argtypes import scenario as _scenario
from train.policies import BUILTIN_POLICIES

PAPER_SCENARIOS = ("paper-sawtooth-ceiling", "paper-pulse-floor")
EVAL_MIX = DEFAULT_MIX  # the four presets: compare's and train's default


def _positive(name: str):
    return at_least(name, 1)


_PY_LITERALS = {"True": True, "False": False, "None": None}
#: the named policies, for the help texts
_NAMED = ", ".join(f"'{n}'" for n in BUILTIN_POLICIES)


def _policy_help(files: str = "or a model .zip") -> str:
    """The help text of a policy argument: the named policies, the shipped models' names."""
    from train.policies import shipped_models

    return (f"{_NAMED}, a shipped model ({', '.join(shipped_models())}) {files}; a model with "
            "@N decides every N control steps (ppo_default@1: on each)")


def _env_kwarg(text: str) -> tuple[str, object]:
    """``KEY=VALUE`` with VALUE parsed as JSON (``0.5``, ``false``, ``[1, 2]``) or as Python's
    ``True``/``False``/``None``; anything else stays a string (``tether=chain``)."""
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--env {text!r}: expected KEY=VALUE")
    key, value = text.split("=", 1)
    if value in _PY_LITERALS:
        return key, _PY_LITERALS[value]
    try:
        parsed = json.loads(value)
    except json.JSONDecodeError:
        parsed = value
    return key, parsed


def _add_eval_args(p: argparse.ArgumentParser, *, many: bool) -> None:
    p.add_argument("--scenario", "--scenarios", dest="scenarios", nargs="+", type=_scenario,
                   default=list(PAPER_SCENARIOS if not many else EVAL_MIX),
                   help="scenario preset(s)")
    p.add_argument("--episodes", type=_positive("--episodes"), default=5, help="seeds per scenario")
    p.add_argument("--seed", type=at_least("--seed", 0), default=0,
                   help="first seed; episode k uses seed + k")
    p.add_argument("--out", default="runs/eval", help="folder for results.json and results.csv")
    p.add_argument("--env", dest="env", action="append", type=_env_kwarg, default=[],
                   metavar="KEY=VALUE", help="gymnasium.make kwarg, e.g. inclination_deg=135")
    p.add_argument("--plot", metavar="DIR", help="write the paper-style figures (PNG) here")
    p.add_argument("--video", metavar="DIR", help="record the first episode as MP4 here")
    p.add_argument("--render", action="store_true",
                   help="watch the episodes in a pygame window (render_mode='human', real time)")
    p.add_argument("--dpi", type=at_least("--dpi", 10, 1000), default=100,
                   help="figure resolution")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m train", description=__doc__.splitlines()[0],
                                formatter_class=DefaultsHelpFormatter)
    from train.main_job import FULL_MAX_MINUTES, FULL_TIMESTEPS, QUICK_TIMESTEPS
    from train.training import MAX_MINUTES

    p.add_argument("--quick", action="store_true", help="the whole pipeline in about a minute")
    p.add_argument("--timesteps", type=_positive("--timesteps"), default=None,
                   help="training budget of the main job [decisions, 4 control steps each] "
                        f"(default: {FULL_TIMESTEPS:,}; with --quick {QUICK_TIMESTEPS:,})")
    p.add_argument("--max-minutes", dest="main_max_minutes", metavar="MINUTES",
                   type=positive_float("--max-minutes", MAX_MINUTES), default=FULL_MAX_MINUTES,
                   help="the main job's training also stops after this wall-clock time [min] "
                        "(not with --quick)")
    p.add_argument("--seed", dest="main_seed", metavar="SEED", type=at_least("--seed", 0),
                   default=0,
                   help="training seed of the main job's PPO (the evaluation seeds stay fixed)")
    p.add_argument("--out", default="runs/main", help="folder of the main job's outputs")
    sub = p.add_subparsers(dest="command")
    from train.experiments.multi_expert import add_expert_for_argument
    from train.imitation import ImitateArgs
    from train.training import BEST_BY, TrainArgs

    T, M = TrainArgs(), ImitateArgs()  # the defaults live in the dataclasses, documented there

    t = sub.add_parser("train", help="train one policy",
                                   formatter_class=DefaultsHelpFormatter)
    from train.recipes import ALGOS

    t.add_argument("--algo", choices=list(ALGOS), default=T.algo,
                   help="residual: PPO on a bounded correction of the PID's action; tqc, "
                        "crossq, recurrent_ppo: sb3-contrib's (docs/TRAINING.md)")
    t.add_argument("--timesteps", type=_positive("--timesteps"), default=T.timesteps,
                   help="environment steps to train for")
    t.add_argument("--max-minutes", type=positive_float("--max-minutes", MAX_MINUTES), default=None,
                   help="also stop after this wall-clock time [min] (a budget in time, e.g. "
                        "for algorithms of different speeds)")
    t.add_argument("--scenario", "--scenarios", dest="scenarios", nargs="+", type=_scenario,
                   default=list(T.scenarios), help="training mix")
    t.add_argument("--n-envs", type=_positive("--n-envs"), default=None,
                   help="parallel training envs (None: the hyperparameter file's n_envs)")
    t.add_argument("--seed", type=at_least("--seed", 0), default=T.seed,
                   help="seed of the model and of the training envs")
    t.add_argument("--hyperparams", metavar="FILE", help="YAML hyperparameters")
    t.add_argument("--resume", metavar="RUN_DIR", help="continue a run from its last checkpoint")
    t.add_argument("--init-from", metavar="MODEL",
                   help="start from a trained model's weights and VecNormalize statistics "
                        "(a .zip or a shipped model's name, e.g. ppo_default; fine-tuning, e.g. "
                        "on another mix); a new run, timesteps from 0")
    t.add_argument("--env", dest="env", action="append", type=_env_kwarg, default=[],
                   metavar="KEY=VALUE", help="gymnasium.make kwarg of the training and evaluation "
                   "envs, e.g. adhesion=agent (a model trained so is evaluated with it too)")
    t.add_argument("--out", default=T.out, help="parent folder of run folders")
    t.add_argument("--name", help="run folder name")
    t.add_argument("--eval-freq", type=at_least("--eval-freq", 0), default=T.eval_freq,
                   help="steps between periodic evaluations (0: none)")
    t.add_argument("--best-by", choices=BEST_BY, default=T.best_by,
                   help="what picks best_model.zip among the periodic evaluations: the highest "
                        "mean return (SB3's), or the highest success rate, ties broken by return")
    t.add_argument("--checkpoint-freq", type=at_least("--checkpoint-freq", 0),
                   default=T.checkpoint_freq,
                   help="steps between checkpoints (0: none)")
    t.add_argument("--tensorboard", action="store_true",
                   help="TensorBoard logs in the run folder (needs tensorboard)")
    t.add_argument("--no-progress", action="store_true",
                   help="no progress bar (on a terminal) nor progress lines (elsewhere, stderr)")

    m = sub.add_parser("imitate", help="fit a PPO network to another policy's actions (DAgger)",
                                   formatter_class=DefaultsHelpFormatter)
    m.add_argument("--expert", default=M.expert, help=_policy_help())
    add_expert_for_argument(m)  # an experiment: train.experiments.multi_expert
    m.add_argument("--scenario", "--scenarios", dest="scenarios", nargs="+", type=_scenario,
                   default=list(M.scenarios), help="presets drawn at every reset")
    m.add_argument("--rounds", type=at_least("--rounds", 0), default=M.rounds,
                   help="DAgger rounds after the expert's own")
    m.add_argument("--expert-episodes", type=_positive("--expert-episodes"),
                   default=M.expert_episodes,
                   help="the expert's own episodes (round 0)")
    m.add_argument("--episodes", type=_positive("--episodes"), default=M.episodes,
                   help="the network's episodes per round")
    m.add_argument("--epochs-first", type=_positive("--epochs-first"), default=M.epochs_first,
                   help="fitting epochs on the expert's data")
    m.add_argument("--epochs", type=_positive("--epochs"), default=M.epochs,
                   help="fitting epochs per later round")
    m.add_argument("--net-arch", type=_positive("--net-arch"), nargs="+",
                   default=list(M.net_arch),
                   help="hidden layer widths of the network")
    m.add_argument("--seed", type=at_least("--seed", 0), default=M.seed, help="first seed")
    m.add_argument("--hyperparams", metavar="FILE", help="PPO YAML of the model built")
    m.add_argument("--out", default=M.out, help="parent folder of run folders")
    m.add_argument("--name", help="run folder name")
    m.add_argument("--env", dest="env", action="append", type=_env_kwarg, default=[],
                   metavar="KEY=VALUE", help="gymnasium.make kwarg, e.g. adhesion=agent")

    e = sub.add_parser("evaluate", help="evaluate one policy on seeded episodes",
                                   formatter_class=DefaultsHelpFormatter)
    e.add_argument("--policy", required=True, help=_policy_help())
    _add_eval_args(e, many=False)

    recipe = ("several policies on the same seeds, one table; NAME=MODEL1,MODEL2,... in "
              "--policies: one recipe's models (statistics over training seeds, "
              "docs/TRAINING.md)")
    c = sub.add_parser("compare", help=recipe, description=recipe,
                                   formatter_class=DefaultsHelpFormatter)
    c.add_argument("--policies", nargs="+", required=True, help=_policy_help("or model files"))
    _add_eval_args(c, many=True)

    k = sub.add_parser("calibrate", help="identify the fidelity model's unknown parameters on "
                       "the paper's Fig. 7 (the ceiling sawtooth) with the PID",
                       formatter_class=DefaultsHelpFormatter)
    k.add_argument("--seeds", type=_positive("--seeds"), default=5,
                   help="episodes per grid point (seeds 0 .. N-1)")
    k.add_argument("--quick", action="store_true", help="small grids: a smoke run of the method")
    k.add_argument("--out", default=None, help="folder for calibration.json")

    from train.sweep import add_arguments as add_sweep_arguments

    add_sweep_arguments(sub.add_parser("sweep", help="a YAML grid of cells and trials on Ray",
                                   formatter_class=DefaultsHelpFormatter))
    from train import ablation, curves, tune_pid

    for name, module, text in (
            ("tune-pid", tune_pid, "re-tune the PID's gains by a grid search over seeds, per "
             "surface class (--write: into baselines/tuned.py)"),
            ("ablation", ablation, "the PID with each of its additions switched off alone, on "
             "the same seeds: a markdown table"),
            ("curves", curves, "learning curves against wall-clock time from run folders, one "
             "line per recipe, the PID's level dashed")):
        module.add_arguments(sub.add_parser(name, help=text,
                                            description=module.__doc__.splitlines()[0],
                                            formatter_class=DefaultsHelpFormatter))
    return p


def _env_kwargs_for(spec: str, a: argparse.Namespace) -> dict:
    """The env kwargs to evaluate ``spec`` with: those a model was trained with (``train
    --env``), overridden by this command's ``--env``."""
    from train.policies import trained_env_kwargs

    kwargs = {**trained_env_kwargs(spec), **dict(a.env)}
    if getattr(a, "render", False):
        kwargs["render_mode"] = "human"
    return kwargs


def policy_names(policies: list[str]) -> list[tuple[str, object]]:
    """``(name, factory)`` per policy spec; model files of the same name (every run's final model
    is ``model.zip``) are told apart by their folder, then by their whole path."""
    from train.action_repeat import split_decision_rate
    from train.policies import make_policy_factory

    made = [make_policy_factory(spec) for spec in policies]
    first = [n for n, _ in made]
    names = [f"{Path(spec).parent.name}/{n}" if first.count(n) > 1 else n
             for spec, n in zip(policies, first)]

    def whole(spec: str) -> str:  # the path without its suffix, with the @N of the spec
        base, every = split_decision_rate(spec)
        return str(Path(base).with_suffix("")) + ("" if every is None else f"@{every}")

    names = [whole(spec) if names.count(n) > 1 else n for spec, n in zip(policies, names)]
    return [(n, f) for n, (_, f) in zip(names, made)]


def cmd_evaluate(policies: list[str], a: argparse.Namespace, *, paper_tables: bool) -> list[dict]:
    from train.evaluate import evaluate, write_results

    # what would fail after the episodes, checked before them: no finished work is thrown away
    from train.policies import check_policy
    from train.report import compare_table, paper_table, write_csv
    from train.stats import check_recipe_models, expand_policies, interval_table, recipe_table

    entries = expand_policies(policies)  # NAME=MODEL1,MODEL2: a recipe's models (train.stats)
    check_recipe_models(entries)
    policies = [spec for spec, _ in entries]
    for spec in policies:
        check_policy(spec, "--policy" if len(policies) == 1 else "--policies")
    for flag, folder in (("--out", a.out), ("--plot", a.plot), ("--video", a.video)):
        if folder and Path(folder).exists() and not Path(folder).is_dir():
            raise ValueError(f"{flag} {folder!r} is a file; give a folder")
    if a.video:
        from train.video import require_moviepy

        try:
            require_moviepy()
        except ImportError as exc:
            raise ValueError(f"--video: {exc}") from None
    records, all_traces = [], {}
    named = [(recipe or n, f) for (n, f), (_, recipe) in zip(policy_names(policies), entries)]
    for spec, (name, factory), (_, recipe) in zip(policies, named, entries):
        env_kwargs = _env_kwargs_for(spec, a)
        for sc in a.scenarios:
            t0 = time.time()
            recs, traces = evaluate(name, factory, sc, a.episodes, a.seed, env_kwargs,
                                    keep_traces=bool(a.plot))
            for r in recs if recipe else ():
                r["model"] = spec  # which of the recipe's models
            records += recs
            all_traces[(name, sc)] = traces
            print(f"evaluated {name} on {sc}: {a.episodes} episodes in {time.time() - t0:.1f} s",
                  file=sys.stderr)
    out = Path(a.out)
    path = write_results(records, out)
    write_csv(records, out / "results.csv")
    print(compare_table(records))
    print("\n" + interval_table(records))
    recipes = recipe_table(records)
    if recipes:
        print("\nacross training seeds (IQM over models x presets, stratified bootstrap):\n"
              + recipes)
    ok = True
    if paper_tables:
        for name, _ in named:
            for sc in a.scenarios:
                table, good = paper_table(sc, [r for r in records
                                               if r["policy"] == name and r["scenario"] == sc],
                                          name)
                if table:
                    print("\n" + table)
                    ok &= good
    if a.plot:
        from train.plots import paper_figures

        for f in paper_figures(all_traces, a.plot, dpi=a.dpi):
            print(f"figure: {f}", file=sys.stderr)
    if a.video:
        from train.video import record_video

        name, factory = named[0]
        env_kwargs = {k: v for k, v in _env_kwargs_for(policies[0], a).items()
                      if k != "render_mode"}  # the video renders its own rgb_array frames
        for sc in a.scenarios:
            print(f"video: {record_video(factory, sc, a.seed, a.video, env_kwargs)}",
                  file=sys.stderr)
    note = ("  (some rows not met; 'NO (known)': a documented deviation, see docs/REPRODUCTION.md)"
            if paper_tables and not ok else "")
    print(f"\nwrote {path}{note}", file=sys.stderr)
    return records


def _start_run(p: argparse.ArgumentParser, run_fn, args, argv: list[str], command: str) -> None:
    """``run_fn(args, the command line from the subcommand on)``; a ``ValueError`` is a usage
    error that names the bad argument; prints the run folder."""
    try:
        run = run_fn(args, [command, *argv[argv.index(command) + 1:]])
    except ValueError as exc:
        p.error(str(exc))
    print(f"run folder: {run}")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    p = build_parser()
    a = p.parse_args(argv)
    if a.command in ("evaluate", "compare"):
        try:  # a bad --policy, --env or --scenario: a usage error that names it, no traceback
            cmd_evaluate([a.policy] if a.command == "evaluate" else a.policies, a,
                         paper_tables=a.command == "evaluate")
        except ValueError as exc:
            p.error(str(exc))
    elif a.command == "calibrate":
        from train.calibrate import CalibrateArgs, calibrate

        calibrate(CalibrateArgs(seeds=a.seeds, quick=a.quick, out=a.out))
    elif a.command == "tune-pid":
        from train.tune_pid import args_from, tune_pid

        tune_pid(args_from(a))
    elif a.command == "ablation":
        from train.ablation import ablation, args_from

        ablation(args_from(a))
    elif a.command == "curves":
        from train.curves import args_from, curves

        print(f"wrote {curves(args_from(a))}")
    elif a.command == "sweep":
        from train.sweep import cli as sweep_cli

        return sweep_cli(a, p, argv)
    elif a.command == "imitate":
        from train.imitation import ImitateArgs, imitate

        args = ImitateArgs(expert=a.expert, expert_for=dict(a.expert_for),
                           scenarios=tuple(a.scenarios), rounds=a.rounds,
                           expert_episodes=a.expert_episodes, episodes=a.episodes,
                           epochs_first=a.epochs_first, epochs=a.epochs,
                           net_arch=tuple(a.net_arch), seed=a.seed, hyperparams=a.hyperparams,
                           out=a.out, name=a.name, env_kwargs=dict(a.env))
        _start_run(p, imitate, args, argv, "imitate")
    elif a.command == "train":
        from train.training import TrainArgs, train

        args = TrainArgs(algo=a.algo, timesteps=a.timesteps, max_minutes=a.max_minutes,
                         scenarios=tuple(a.scenarios), n_envs=a.n_envs, seed=a.seed,
                         hyperparams=a.hyperparams, out=a.out,
                         name=a.name, eval_freq=a.eval_freq, best_by=a.best_by,
                         checkpoint_freq=a.checkpoint_freq,
                         tensorboard=a.tensorboard, progress_bar=not a.no_progress,
                         resume=a.resume, init_from=a.init_from, env_kwargs=dict(a.env))
        _start_run(p, train, args, argv, "train")
    else:
        from train.main_job import main_job

        main_job(quick=a.quick, timesteps=a.timesteps, out=a.out, seed=a.main_seed,
                 max_minutes=a.main_max_minutes, argv=argv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
