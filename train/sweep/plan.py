"""Expanding a validated grid into evaluation cells and training trials."""

from __future__ import annotations

import itertools
import json
import math
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from train.policies import find_model, shipped_models, trained_env_kwargs
from train.sweep.grid import (
    AXES,
    BUILTIN_POLICIES,
    CELL_FORMAT,
    LEARNED_MODES,
)
from train.sweep.keys import canonical, config_hash, model_digest


@dataclass
class Cell:
    """One evaluation episode: a policy on a scenario with overrides, one seed."""

    hash: str
    key: dict  # what the hash is of
    policy: str  # label in the records
    scenario: str
    seed: int
    env_kwargs: dict
    info: dict  # the record's "cell" dict
    kind: str  # "builtin", "model" or "train"
    spec: str | None = None  # builtin name or model file
    trial: str | None = None  # trial name (kind "train")

    def payload(self) -> dict:
        return {"hash": self.hash, "policy": self.policy, "scenario": self.scenario,
                "seed": self.seed, "env_kwargs": self.env_kwargs, "kind": self.kind,
                "spec": self.spec, "model_name": Path(self.spec).name if self.spec else None}


@dataclass
class Trial:
    """One training run (Ray Tune trial) and the cells its model is evaluated on."""

    name: str
    label: str
    hash: str
    key: dict  # the training configuration (hashed)
    hyperparams: dict  # the full hyperparameters
    cpus: int
    checkpoint_freq: int
    cells: list[Cell] = field(default_factory=list)


@dataclass
class Plan:
    grid: dict
    cells: list[Cell]
    trials: dict[str, Trial]


def _sample_points(hp: dict, n: int, rng: np.random.Generator) -> list[tuple[dict, dict]]:
    """(full override values, the varied ones) per trial point: grid x ``n`` random samples."""
    grid_keys = sorted(k for k, v in hp.items() if isinstance(v, dict) and "grid" in v)
    rand_keys = sorted(k for k, v in hp.items() if isinstance(v, dict) and "grid" not in v)
    fixed = {k: v for k, v in hp.items() if not isinstance(v, dict)}
    points = []
    for combo in itertools.product(*(hp[k]["grid"] for k in grid_keys)):
        for _ in range(n):
            varied = dict(zip(grid_keys, combo))
            for k in rand_keys:
                (kind, vals), = hp[k].items()
                if kind == "choice":
                    varied[k] = vals[int(rng.integers(len(vals)))]
                elif kind == "uniform":
                    varied[k] = float(rng.uniform(vals[0], vals[1]))
                elif kind == "loguniform":
                    varied[k] = float(math.exp(rng.uniform(math.log(vals[0]), math.log(vals[1]))))
                else:  # randint, inclusive
                    varied[k] = int(rng.integers(vals[0], vals[1] + 1))
            points.append(({**fixed, **varied}, varied))
    return points


def _fmt(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", text).strip("_")[:80]


def _eval_cells(spec: dict) -> list[tuple[str, dict, dict, int]]:
    """(scenario, env_kwargs, axis values, seed) of every evaluation cell of ``spec``."""
    out = []
    for (scenario, overrides), *axis_vals, seed in itertools.product(
            spec["scenarios"], *(spec[k] for k in AXES), spec["seeds"]):
        axes = dict(zip(AXES.values(), axis_vals))
        env_kwargs = {**spec["env_kwargs"], **overrides,
                      **{k: v for k, v in axes.items() if v is not None}}
        out.append((scenario, env_kwargs, axes, seed))
    return out


def _check_envs(cells: list[Cell], source: str) -> None:
    """Build each distinct env once: bad overrides fail now, naming the cell."""
    from train.evaluate import make_env

    seen = set()
    for c in cells:
        k = config_hash({"s": c.scenario, "kw": c.env_kwargs})
        if k in seen:
            continue
        seen.add(k)
        try:
            make_env(c.scenario, **c.env_kwargs).close()
        except Exception as exc:
            raise ValueError(f"{source}: scenario {c.scenario!r} with {c.env_kwargs}: "
                             f"{exc}") from exc


def expand(grid: dict, learned: str | None = None, *, check_envs: bool = True) -> Plan:
    """The cells and trials of a validated grid. ``learned`` overrides the grid's mode.

    A learned entry with a ``model`` (a file or a shipped model's name) uses it in mode
    ``model`` (a missing one is an error naming it); in mode ``train``, or with no ``model``, it
    is trained with its budget.
    """
    from train.recipes import load_hyperparams

    learned = learned or grid["learned"]
    if learned not in LEARNED_MODES:
        raise ValueError(f"--learned {learned!r}: choose one of {list(LEARNED_MODES)}")
    cells: list[Cell] = []
    trials: dict[str, Trial] = {}
    for i, a in enumerate(grid["algorithms"]):
        where = f"{grid['source']}.algorithms[{i}] ({a['name']!r})"
        combos = _eval_cells(a["evaluate"])
        use_model = a["model"] is not None and (learned == "model" or a["train"] is None)
        if a["algo"] in BUILTIN_POLICIES or use_model:
            if a["algo"] in BUILTIN_POLICIES:
                kind, spec, source = "builtin", a["algo"], {"kind": "builtin", "spec": a["algo"]}
            else:  # a model file, or a shipped model's name (from any folder)
                kind, path = "model", find_model(a["model"])
                if path is None:
                    hint = (f"; or train it with --learned train (budget "
                            f"{a['train']['timesteps']} steps)" if a["train"] else "")
                    raise ValueError(f"{where}: model file {a['model']!r} does not exist "
                                     f"(relative to {Path.cwd()}), nor is it a shipped model's "
                                     f"name ({', '.join(shipped_models())}){hint}")
                spec = str(path)
                source = {"kind": "model", "file": path.name, "sha256": model_digest(spec)}
            # a model is evaluated with the env kwargs it was trained with (its run record's
            # ``train --env``), under the cell's own, as ``python -m train compare`` does
            trained = trained_env_kwargs(spec) if kind == "model" else {}
            for scenario, cell_kwargs, axes, seed in combos:
                env_kwargs = {**trained, **cell_kwargs}
                key = {"format": CELL_FORMAT, "policy": a["name"], "source": source,
                       "scenario": scenario, "env_kwargs": env_kwargs, "seed": seed,
                       "episodes": 1}
                h = config_hash(key)
                info = {"hash": h, "source": kind, **axes, "env_kwargs": env_kwargs}
                if kind == "model":
                    info["model"] = a["model"]  # as the grid names it
                cells.append(Cell(h, key, a["name"], scenario, seed, env_kwargs, info, kind, spec))
            continue
        t = a["train"]
        base = load_hyperparams(a["algo"])
        rng = np.random.default_rng([grid["sample_seed"],
                                     int(config_hash({"name": a["name"]}, 8), 16)])
        points = _sample_points(t["hyperparams"], t["num_samples"], rng)
        labels: list[str] = []
        for k, (overrides, varied) in enumerate(points):
            label = a["name"]
            if len(points) > 1:
                label += "[" + ",".join(f"{n}={_fmt(v)}" for n, v in sorted(varied.items())) + "]"
            if label in labels:
                label = f"{label}#{k}"
            labels.append(label)
            hp = {**base, **overrides}
            n_envs = int(t["n_envs"] or hp.get("n_envs", 1))
            hp["n_envs"] = n_envs
            for train_seed in t["seeds"]:
                tkey = {"algo": a["algo"], "timesteps": t["timesteps"],
                        "scenarios": t["scenarios"], "n_envs": n_envs, "seed": train_seed,
                        "hyperparams": hp, "env_kwargs": t["env_kwargs"],
                        "eval_freq": t["eval_freq"], "eval_episodes": t["eval_episodes"]}
                th = config_hash(tkey)
                tname = _slug(f"{label}-s{train_seed}-{th[:8]}")
                trial = Trial(tname, label, th, tkey, hp, n_envs, t["checkpoint_freq"])
                trials[tname] = trial
                for scenario, env_kwargs, axes, seed in combos:
                    key = {"format": CELL_FORMAT, "policy": label,
                           "source": {"kind": "train", "config": tkey},
                           "scenario": scenario, "env_kwargs": env_kwargs, "seed": seed,
                           "episodes": 1}
                    h = config_hash(key)
                    info = {"hash": h, "source": "train", **axes, "env_kwargs": env_kwargs,
                            "train_seed": train_seed, "trial": tname,
                            "hyperparams": canonical(varied)}
                    cell = Cell(h, key, label, scenario, seed, env_kwargs, info, "train",
                                trial=tname)
                    trial.cells.append(cell)
                    cells.append(cell)
    hashes = [c.hash for c in cells]
    if len(set(hashes)) != len(hashes):
        raise ValueError(f"{grid['source']}: some cells are listed twice (same policy, "
                         "scenario, overrides and seed)")
    if check_envs:
        _check_envs(cells, grid["source"])
    return Plan(grid, cells, trials)


# ====================================================================== cell store

def cell_path(cells_dir: Path, h: str) -> Path:
    return Path(cells_dir) / f"{h}.json"


def read_cell(cells_dir: Path, cell: Cell) -> dict | None:
    """The stored result of ``cell``, or None if it is missing, unreadable or not this cell's."""
    path = cell_path(cells_dir, cell.hash)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if data.get("key") != canonical(cell.key) or not data.get("records"):
        return None
    return data


def write_cell(cells_dir: Path, cell: Cell, records: list[dict], elapsed: float) -> Path:
    """Atomically store a finished cell (temp file + ``os.replace``)."""
    from train.evaluate import _json_default

    path = cell_path(cells_dir, cell.hash)
    data = {"hash": cell.hash, "key": canonical(cell.key),
            "records": [{**r, "cell": cell.info} for r in records],
            "elapsed_s": elapsed, "finished": time.strftime("%Y-%m-%dT%H:%M:%S")}
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1, default=_json_default))
    os.replace(tmp, path)
    return path


# ====================================================================== workers
