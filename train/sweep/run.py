"""Running a sweep on Ray: evaluation cells as tasks, training trials as Tune trials."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from train.sweep.grid import import_ray, load_grid
from train.sweep.keys import as_float, canonical, kw_text, model_files
from train.sweep.plan import Cell, Trial, cell_path, expand, read_cell, write_cell
from train.sweep.report import merge, write_outputs


def _eval_cell(payload: dict, blob: dict[str, bytes] | None = None) -> tuple[list[dict], float]:
    """Ray task body: the records of one cell (a model arrives as its files' bytes)."""
    import tempfile

    from train.evaluate import evaluate
    from train.policies import make_policy_factory

    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="sweep-model-") as tmp:
        if payload["kind"] == "model":
            import torch

            torch.set_num_threads(1)
            for name, data in (blob or {}).items():
                (Path(tmp) / name).write_bytes(data)
            spec = str(Path(tmp) / payload["model_name"])
        else:
            spec = payload["spec"]
        _, factory = make_policy_factory(spec)
        records, _ = evaluate(payload["policy"], factory, payload["scenario"], 1, payload["seed"],
                              payload["env_kwargs"])
    return records, time.time() - t0


def _die_with_parent() -> None:  # pragma: no cover - runs in the child
    """Linux: the training subprocess gets SIGTERM if the trial's process dies."""
    try:
        import ctypes
        import signal

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def _progress(run: Path) -> dict[str, float]:
    """What the run folder says so far: episodes (monitor) and SB3 evaluations."""
    out: dict[str, float] = {}
    lengths, returns = [], []
    for f in sorted((run / "monitor").glob("**/*.monitor.csv")):  # monitor/session<N>/
        try:
            rows = f.read_text().splitlines()[2:]
            for row in rows:
                r, l_, *_ = row.split(",")
                returns.append(float(r))
                lengths.append(int(l_))
        except (OSError, ValueError):
            continue
    if lengths:
        out.update(episodes=len(lengths), timesteps=int(sum(lengths)),
                   train_return_mean=float(np.mean(returns[-10:])))
    try:
        with np.load(run / "evaluations.npz") as ev:
            out.update(eval_timesteps=int(ev["timesteps"][-1]),
                       eval_return_mean=float(np.mean(ev["results"][-1])),
                       evaluations=int(len(ev["timesteps"])))
    except (OSError, ValueError, KeyError, IndexError):  # absent, being written, or empty
        pass
    return out


def _trained(run: Path, timesteps: int) -> bool:
    try:
        rec = json.loads((run / "model.json").read_text())
    except (OSError, ValueError):
        return False
    return ((run / "model.zip").is_file() and not rec.get("interrupted")
            and int(rec.get("timesteps", 0)) >= timesteps)


def train_trial(t: dict, report: Callable[[dict], None] | None = None,
                poll_s: float = 2.0) -> Path:
    """Train one trial in a subprocess (or skip: already trained; or resume its checkpoint)."""
    run = Path(t["run_dir"])
    if _trained(run, t["key"]["timesteps"]):
        return run
    run.parent.mkdir(parents=True, exist_ok=True)
    if run.is_dir() and not (run / "checkpoints" / "last.zip").is_file():
        shutil.rmtree(run)  # a trial that stopped before its first checkpoint starts afresh
    hp_file = run.parent / f"{run.name}.hyperparams.yaml"
    hp_file.write_text(yaml.safe_dump({"default": t["hyperparams"]}, sort_keys=True))
    key = t["key"]
    args = {"algo": key["algo"], "timesteps": key["timesteps"], "scenarios": key["scenarios"],
            "n_envs": key["n_envs"], "seed": key["seed"], "hyperparams": str(hp_file),
            "out": str(run.parent), "name": run.name, "eval_freq": key["eval_freq"],
            "eval_episodes": key["eval_episodes"], "checkpoint_freq": t["checkpoint_freq"],
            "progress_bar": False, "env_kwargs": key["env_kwargs"],
            "resume": str(run) if (run / "checkpoints" / "last.zip").is_file() else None}
    args_file = run.parent / f"{run.name}.trainargs.json"
    args_file.write_text(json.dumps({"args": args, "argv": t["argv"]}, indent=1))
    env = trial_environ()
    log = run.parent / f"{run.name}.log"
    cmd = [sys.executable, "-m", "train.sweep", "--train-trial", str(args_file)]
    with log.open("a") as logf:
        proc = subprocess.Popen(cmd, stdout=logf, stderr=subprocess.STDOUT, env=env,
                                cwd=str(run.parent),
                                preexec_fn=_die_with_parent if sys.platform == "linux" else None)
        try:
            last: dict = {}
            while proc.poll() is None:
                time.sleep(poll_s)
                now = _progress(run)
                if report is not None and now and now != last:
                    report({**now, "phase": "train"})
                    last = now
        finally:
            if proc.poll() is None:
                proc.terminate()
                proc.wait(timeout=30)
    if proc.returncode != 0 or not _trained(run, key["timesteps"]):
        tail = "\n".join(log.read_text().splitlines()[-30:])
        raise RuntimeError(f"training {run.name} failed (exit {proc.returncode}); log {log}:\n"
                           f"{tail}")
    return run


def _trial_fn(config: dict, trials: dict[str, dict]) -> None:
    """Ray Tune trainable: train, report progress, evaluate the model on the trial's cells."""
    from ray import tune

    from train.evaluate import evaluate
    from train.policies import make_policy_factory

    t = trials[config["trial"]]
    t0 = time.time()
    run = train_trial(t, report=tune.report)
    train_s = time.time() - t0
    import torch

    torch.set_num_threads(1)
    _, factory = make_policy_factory(str(run / "model.zip"))
    results, summary = {}, []
    for c in t["cells"]:
        t1 = time.time()
        records, _ = evaluate(c["policy"], factory, c["scenario"], 1, c["seed"], c["env_kwargs"])
        results[c["hash"]] = {"records": records, "elapsed_s": time.time() - t1}
        summary += records
    from train.evaluate import _json_default

    final: dict[str, Any] = {**_progress(run), "phase": "done", "train_wall_s": train_s,
                             "cells": len(t["cells"])}
    for m in ("success", "rms_cross_track_scan_mm", "coverage", "return"):
        vals = [as_float(r["metrics"].get(m)) for r in summary]
        vals = [v for v in vals if not math.isnan(v)]
        if vals:
            final[f"cells_{m}_mean"] = float(np.mean(vals))  # the sweep's own cells
    final["records_json"] = json.dumps(results, default=_json_default)
    tune.report(final)


def _train_trial_main(argv: list[str]) -> int:
    """``python -m train.sweep --train-trial ARGS.json``: one ``train(TrainArgs(...))``."""
    from train.training import TrainArgs, train

    data = json.loads(Path(argv[1]).read_text())
    args = dict(data["args"])
    args["scenarios"] = tuple(args["scenarios"])
    run = train(TrainArgs(**args), data.get("argv"))
    print(f"run folder: {run}", flush=True)
    return 0


# ====================================================================== driver

def init_ray(address: str | None = None, num_cpus: int | None = None,
             working_dir: str | None = None) -> bool:
    """Connect to ``address`` (or ``RAY_ADDRESS``), else start a local instance. True if started
    here (the caller shuts it down); an already initialised Ray is used as it is."""
    ray = import_ray()
    if ray.is_initialized():
        return False
    address = address or os.environ.get("RAY_ADDRESS") or None
    kwargs: dict[str, Any] = {}
    if working_dir:
        kwargs["runtime_env"] = {"working_dir": str(working_dir),
                                 "excludes": [".git", ".venv", "runs", "**/__pycache__"]}
    if address:
        _check_reachable(address)
        try:
            ray.init(address=address, **kwargs)
        except ConnectionError as exc:
            raise ValueError(f"--address / RAY_ADDRESS {address!r}: no Ray cluster found "
                             f"({exc}); start one with 'ray start --head' or drop --address"
                             ) from None
    else:
        ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, **kwargs)
    return True


def trial_environ() -> dict[str, str]:
    """The environment of a training trial's subprocess: this copy of the project first on
    ``PYTHONPATH`` (also when Ray ships it as a runtime_env working_dir), one OpenMP thread."""
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parents[2])  # train/sweep/run.py -> the project root
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    env.setdefault("OMP_NUM_THREADS", "1")  # a small MLP: one thread is fastest
    return env


#: how long to wait for a Ray head's port to answer before giving up [s]
CONNECT_TIMEOUT_S = 5.0


def _check_reachable(address: str) -> None:
    """A ``HOST:PORT`` address must accept a TCP connection within ``CONNECT_TIMEOUT_S``:
    ``ray.init`` would retry an unreachable one for ever. ``auto`` and ``ray://`` are left to
    Ray."""
    import socket

    if address == "auto" or "://" in address:
        return
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError(f"--address / RAY_ADDRESS {address!r}: expected HOST:PORT or 'auto'")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise ValueError(f"--address / RAY_ADDRESS {address!r}: no Ray head answers there "
                         f"({exc}); start one with 'ray start --head --port={port}'") from None


def _run_tasks(ray, cells: list[Cell], cells_dir: Path, log) -> tuple[int, int]:
    remote = ray.remote(num_cpus=1, max_retries=0)(_eval_cell)
    blobs: dict[str, Any] = {}
    futures = {}
    for c in cells:
        blob = None
        if c.kind == "model":
            if c.spec not in blobs:
                blobs[c.spec] = ray.put({p.name: p.read_bytes() for p in model_files(c.spec)})
            blob = blobs[c.spec]
        futures[remote.remote(c.payload(), blob)] = c
    done = failed = 0
    n = len(futures)
    pending = list(futures)
    while pending:
        ready, pending = ray.wait(pending, num_returns=1)
        for f in ready:
            c = futures.pop(f)
            try:
                records, elapsed = ray.get(f)
            except Exception as exc:
                failed += 1
                log(f"cell {c.hash} FAILED ({c.policy}, {c.scenario}, seed {c.seed}): {exc}")
                continue
            write_cell(cells_dir, c, records, elapsed)
            done += 1
            log(f"[{done + failed}/{n}] {c.policy} {c.scenario} seed {c.seed} "
                f"{kw_text(c.env_kwargs)} {elapsed:.1f} s")
    return done, failed


def _run_trials(ray, trials: list[tuple[Trial, list[Cell]]], out: Path, argv: list[str],
                log, verbose: int) -> tuple[int, int]:
    from ray import tune

    total = float(ray.cluster_resources().get("CPU", 1))
    configs = {}
    for trial, pending in trials:
        configs[trial.name] = {
            "name": trial.name, "run_dir": str(out / "runs" / trial.name),
            "key": canonical(trial.key), "hyperparams": trial.hyperparams,
            "checkpoint_freq": trial.checkpoint_freq, "argv": argv,
            "cpus": max(1, min(trial.cpus, int(total))), "cells": [c.payload() for c in pending]}
    by_name = {t.name: pending for t, pending in trials}
    cpus = {k: v["cpus"] for k, v in configs.items()}
    # the configs travel through the object store; Tune's own config is just the trial's name
    trainable = tune.with_resources(tune.with_parameters(_trial_fn, trials=configs),
                                    lambda cfg: {"cpu": cpus[cfg["trial"]]})
    name = lambda tr: tr.config["trial"]  # noqa: E731
    tuner = tune.Tuner(
        trainable, param_space={"trial": tune.grid_search(list(configs))},
        tune_config=tune.TuneConfig(trial_name_creator=name, trial_dirname_creator=name),
        run_config=tune.RunConfig(name=time.strftime("tune-%Y%m%d-%H%M%S"),
                                  storage_path=str(out / "tune"), verbose=verbose,
                                  failure_config=tune.FailureConfig(max_failures=0)))
    log(f"training {len(configs)} trial(s) with Ray Tune: {', '.join(by_name)}")
    results = tuner.fit()
    done = failed = 0
    for res in results:
        tname = res.config["trial"]
        pending = by_name[tname]
        payload = (res.metrics or {}).get("records_json")
        if res.error is not None or payload is None:
            failed += len(pending)
            why = (f"FAILED: {res.error}" if res.error is not None else
                   "did not finish (interrupted); run the sweep again to resume it")
            log(f"trial {tname} {why}")
            continue
        got = json.loads(payload)
        for c in pending:
            if c.hash in got:
                write_cell(out / "cells", c, got[c.hash]["records"], got[c.hash]["elapsed_s"])
                done += 1
            else:
                failed += 1
        log(f"trial {tname}: trained in {res.metrics.get('train_wall_s', 0):.0f} s, "
            f"{len(pending)} cell(s) evaluated")
    return done, failed


def run_sweep(grid: str | Path | Mapping, out: str | Path | None = None, *,
              address: str | None = None, num_cpus: int | None = None,
              learned: str | None = None, working_dir: str | None = None,
              dry_run: bool = False, verbose: int = 1, argv: list[str] | None = None,
              log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Run the missing cells of a grid, merge all of them; return counts and the records.

    Returns ``{"out", "cells", "done_before", "executed", "failed", "records", "summary",
    "trials", "interrupted"}``; ``executed`` counts the cells run now (0 when everything was
    done); ``interrupted``: Ctrl-C stopped it (what finished is merged).
    """
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    t0 = time.time()
    g = load_grid(grid)
    plan = expand(g, learned)
    out = Path(out or g["out"] or Path("runs") / "sweeps" / g["name"]).resolve()
    cells_dir = out / "cells"
    done_before = [c for c in plan.cells if read_cell(cells_dir, c) is not None]
    done_set = {c.hash for c in done_before}
    todo = [c for c in plan.cells if c.hash not in done_set]
    tasks = [c for c in todo if c.kind != "train"]
    trials = [(t, [c for c in t.cells if c.hash not in done_set])
              for t in plan.trials.values()]
    trials = [(t, pending) for t, pending in trials if pending]
    n = len(plan.cells)
    executed = failed = 0
    interrupted = False
    if dry_run:
        log(f"{g['name']}: {n} cells ({len(done_before)} done), {len(plan.trials)} trial(s) "
            f"({len(trials)} to run); out {out}")
        for c in todo:
            log(f"  todo {c.hash} {c.policy} {c.scenario} seed {c.seed} {kw_text(c.env_kwargs)}")
        return {"out": str(out), "cells": n, "done_before": len(done_before), "executed": 0,
                "failed": 0, "records": [], "summary": "", "trials": len(trials)}
    if not todo:
        log(f"all {n} cells are done; nothing to run ({out})")
    else:
        log(f"{g['name']}: {n} cells, {len(done_before)} done, running {len(tasks)} as Ray "
            f"tasks and {len(todo) - len(tasks)} in {len(trials)} training trial(s); out {out}")
        ray = import_ray(tune=bool(trials))
        started = init_ray(address, num_cpus, working_dir)  # before OUT: a bad address leaves none
        cells_dir.mkdir(parents=True, exist_ok=True)
        (out / "grid.yaml").write_text(Path(g["source"]).read_text()
                                       if Path(g["source"]).is_file() else
                                       yaml.safe_dump(canonical(g), sort_keys=False))
        try:
            if tasks:
                d, f = _run_tasks(ray, tasks, cells_dir, log)
                executed, failed = executed + d, failed + f
            if trials:
                d, f = _run_trials(ray, trials, out, argv or ["sweep"], log, verbose)
                executed, failed = executed + d, failed + f
        except KeyboardInterrupt:  # the finished cells are on disk: merge them, say so
            interrupted = True
            log("interrupted: the finished cells are kept; run the same command to resume")
        finally:
            if started:
                ray.shutdown()
    records = merge(plan, cells_dir)
    summary = ""
    if records:
        summary = write_outputs(records, out, g["metrics"], [a["name"] for a in g["algorithms"]])
        print(summary)
    missing = n - sum(1 for c in plan.cells if cell_path(cells_dir, c.hash).is_file())
    log(f"{executed} cell(s) run now, {failed} failed, {n - missing}/{n} done; "
        f"{time.time() - t0:.0f} s; outputs in {out}")
    return {"out": str(out), "cells": n, "done_before": len(done_before), "executed": executed,
            "failed": failed, "records": records, "summary": summary, "trials": len(trials),
            "interrupted": interrupted}
