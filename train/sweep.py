"""Sweeps on Ray: seeds x scenarios x algorithms x hyperparameters, local or on a cluster.

    python -m train sweep --grid train/grids/paper_comparison.yaml
    python -m train sweep --grid tiny --out runs/sweeps/tiny --dry-run
    python -m train sweep --grid my.yaml --address HEAD:6379      # an existing Ray cluster

A YAML grid (schema in ``docs/SWEEPS.md``) expands into *evaluation cells* (one policy, one
scenario with its overrides, one seed: one ``train.evaluate.evaluate`` episode) and *training
trials* (one ``train.training.train`` run per algorithm x hyperparameter point x training seed).
Cells of ``pid``/``pid-paper``/model files run as Ray tasks; trials run as Ray Tune trials, each
training in a subprocess (SB3 wants a main thread), reporting its progress to Tune, then
evaluating its model on its cells and reporting their metrics at the end.

Every cell is keyed by a hash of its configuration (policy, scenario, overrides, seed, and the
model files' content hash or the full training configuration); a finished cell is stored as
``OUT/cells/<hash>.json`` (written atomically), so a sweep started again runs only what is missing.
At the end the cells of the grid are merged into ``OUT/results.json`` (``evaluate``'s records plus
a ``"cell"`` dict), ``OUT/results.csv``, ``OUT/summary.md`` (mean ± std and 95 % interval over
seeds per group) and ``OUT/plots/<metric>.png``.

Ray is optional (``pip install -e ".[sweep]"``) and imported only inside the functions that run.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import itertools
import json
import math
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

GRID_DIR = Path(__file__).resolve().parent / "grids"
INSTALL_HINT = 'Ray is needed for sweeps; install it with: pip install -e ".[sweep]"'
#: bump when the meaning of a cell's key changes (invalidates stored cells)
CELL_FORMAT = 1

BUILTIN_POLICIES = ("pid", "pid-paper")
LEARNED_ALGOS = ("ppo", "sac", "residual")
#: grid axis -> the gymnasium.make kwarg it sets (``scenarios`` and ``seeds`` are special)
AXES = {"inclinations": "inclination_deg", "area_yaws": "area_yaw_deg", "tethers": "tether"}
EVAL_KEYS = ("scenarios", *AXES, "seeds", "env_kwargs")
TOP_KEYS = ("name", "description", "out", "learned", "sample_seed", "metrics", "algorithms",
            *EVAL_KEYS)
ENTRY_KEYS = ("algo", "name", "model", "train", "evaluate")
TRAIN_KEYS = ("timesteps", "seeds", "scenarios", "n_envs", "hyperparams", "num_samples",
              "eval_freq", "eval_episodes", "checkpoint_freq", "env_kwargs")
RANGE_KINDS = ("grid", "choice", "uniform", "loguniform", "randint")
LEARNED_MODES = ("model", "train")
#: config objects the env takes as nested mappings, besides ScenarioConfig fields
NESTED_ENV_KWARGS = ("physics", "task", "reward", "randomization")
#: default metrics of the summary table and plots
SUMMARY_METRICS = ("success", "max_cross_track_scan_mm", "rms_cross_track_scan_mm",
                   "max_abs_heading_scan_rad", "episode_time_s", "coverage", "energy_J")
#: two-sided 95 % Student t quantiles, df = 1..30
T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
       2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060,
       2.056, 2.052, 2.048, 2.045, 2.042)


class RayMissing(ImportError):
    """Ray (or Ray Tune) is not installed; the message says how to install it."""


def import_ray(tune: bool = False):
    """``ray`` (and check ``ray.tune``), or :class:`RayMissing` naming the install command."""
    try:
        import ray

        if tune:
            import ray.tune  # noqa: F401
    except ImportError as exc:
        raise RayMissing(f"{INSTALL_HINT} ({exc})") from exc
    return ray


# ====================================================================== hashing

def canonical(x: Any) -> Any:
    """A JSON-ready copy with tuples as lists and integral floats as ints (so 135 == 135.0)."""
    if isinstance(x, Mapping):
        return {str(k): canonical(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [canonical(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return int(x) if x.is_integer() and abs(x) < 2**53 else x
    if x is None or isinstance(x, str):
        return x
    raise TypeError(f"cannot hash a {type(x).__name__} ({x!r}) in a sweep config")


def config_hash(config: Mapping[str, Any], n: int = 16) -> str:
    """Stable hex digest of a config: key order, tuples vs lists, 1 vs 1.0 do not matter."""
    text = json.dumps(canonical(config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:n]


def model_files(path: str | Path) -> list[Path]:
    """A model file and those of its sidecars that exist (all of them define the policy)."""
    from train.policies import sidecars

    path = Path(path)
    return [path, *(p for p in sidecars(path) if p.is_file())]


def model_digest(path: str | Path) -> str:
    """sha256 over the contents of a model file and its sidecars."""
    h = hashlib.sha256()
    for p in model_files(path):
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


# ====================================================================== grid validation

def _check_keys(data: Mapping, valid: tuple[str, ...], kind: str) -> None:
    from vortex_env.config import unknown_key_error

    if not isinstance(data, Mapping):
        raise ValueError(f"{kind}: expected a mapping, got {data!r}")
    for key in data:
        if key not in valid:
            raise unknown_key_error(kind, str(key), list(valid))


def _as_list(value: Any, where: str) -> list:
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError(f"{where}: an empty list; give at least one value (or omit it)")
        return list(value)
    return [value]


def _seeds(value: Any, where: str) -> list[int]:
    if isinstance(value, Mapping):
        _check_keys(value, ("start", "count"), f"{where} key")
        start, count = value.get("start", 0), value.get("count")
        if not isinstance(start, int) or isinstance(start, bool):
            raise ValueError(f"{where}.start={start!r} must be an integer")
        if not isinstance(count, int) or isinstance(count, bool) or count < 1:
            raise ValueError(f"{where}.count={count!r} must be an integer >= 1")
        return list(range(start, start + count))
    seeds = _as_list(value, where)
    for s in seeds:
        if not isinstance(s, int) or isinstance(s, bool):
            raise ValueError(f"{where}: seed {s!r} must be an integer")
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"{where}: repeated seeds in {seeds}")
    return seeds


def _env_kwargs(value: Any, where: str) -> dict:
    from vortex_env.scenarios import ScenarioConfig

    if value is None:
        return {}
    valid = tuple(f for f in ScenarioConfig.__dataclass_fields__ if f != "path")
    _check_keys(value, valid + NESTED_ENV_KWARGS, f"env kwarg in {where}")
    return dict(value)


def _scenarios(value: Any, where: str) -> list[tuple[str, dict]]:
    from vortex_env.config import unknown_key_error
    from vortex_env.scenarios import SCENARIOS

    out = []
    for item in _as_list(value, where):
        if isinstance(item, Mapping):
            if len(item) != 1:
                raise ValueError(f"{where}: {item!r}: write a scenario with overrides as "
                                 "`NAME: {field: value, ...}` (one name per item)")
            (name, overrides), = item.items()
        else:
            name, overrides = item, {}
        if not isinstance(name, str) or name not in SCENARIOS:
            raise unknown_key_error(f"scenario in {where}", str(name), list(SCENARIOS))
        out.append((name, _env_kwargs(overrides, f"{where}: {name}")))
    return out


def _axis(key: str, value: Any, where: str) -> list:
    from vortex_env.config import unknown_key_error
    from vortex_env.scenarios import TETHER_KINDS

    values = _as_list(value, f"{where}.{key}")
    for v in values:
        if v is None:
            continue  # the preset's own value
        if key == "tethers":
            if not isinstance(v, str) or v not in TETHER_KINDS:
                raise unknown_key_error(f"tether in {where}.{key}", str(v), list(TETHER_KINDS))
        elif isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where}.{key}: {v!r} must be a number [deg] or null (preset)")
    if len(set(map(repr, values))) != len(values):
        raise ValueError(f"{where}.{key}: repeated values in {values}")
    return values


def _eval_spec(data: Mapping, where: str, base: dict | None = None) -> dict:
    """The evaluation axes of ``data`` (top level, or an entry's ``evaluate``) over ``base``."""
    spec = dict(base or {"scenarios": None, **{k: [None] for k in AXES}, "seeds": [0],
                         "env_kwargs": {}})
    if "scenarios" in data:
        spec["scenarios"] = _scenarios(data["scenarios"], f"{where}.scenarios")
    for key in AXES:
        if key in data:
            spec[key] = _axis(key, data[key], where)
    if "seeds" in data:
        spec["seeds"] = _seeds(data["seeds"], f"{where}.seeds")
    if "env_kwargs" in data:
        spec["env_kwargs"] = {**spec["env_kwargs"],
                              **_env_kwargs(data["env_kwargs"], f"{where}.env_kwargs")}
    return spec


def _number(x: Any) -> Any:
    """YAML 1.1 reads ``1e-4`` as a string: accept number-looking strings as floats."""
    if isinstance(x, str):
        try:
            return float(x)
        except ValueError:
            return x
    return x


def _hyperparams(algo: str, data: Any, where: str) -> dict:
    from train.algorithms import NON_ALGO_KEYS, PPO_KEYS, SAC_KEYS
    from vortex_env.config import unknown_key_error

    if data is None:
        return {}
    allowed = tuple(sorted(set(NON_ALGO_KEYS) | set(SAC_KEYS if algo == "sac" else PPO_KEYS)))
    _check_keys(data, allowed, f"{algo} hyperparameter in {where}")
    out = {}
    for key, value in data.items():
        if isinstance(value, Mapping):
            if len(value) != 1:
                raise ValueError(f"{where}.{key}: a range is one of {list(RANGE_KINDS)} "
                                 f"with its values, e.g. {{grid: [1, 2]}}; got {value!r}")
            (kind, vals), = value.items()
            if kind not in RANGE_KINDS:
                raise unknown_key_error(f"range kind in {where}.{key}", str(kind),
                                        list(RANGE_KINDS))
            vals = [_number(v) for v in _as_list(vals, f"{where}.{key}.{kind}")]
            if kind in ("uniform", "loguniform", "randint"):
                if len(vals) != 2 or not all(isinstance(v, (int, float)) for v in vals) \
                        or not vals[0] < vals[1]:
                    raise ValueError(f"{where}.{key}.{kind}: expected [low, high] with "
                                     f"low < high; got {vals!r}")
                if kind == "loguniform" and vals[0] <= 0:
                    raise ValueError(f"{where}.{key}.loguniform: low={vals[0]} must be > 0")
                if kind == "randint" and not all(isinstance(v, int) for v in vals):
                    raise ValueError(f"{where}.{key}.randint: bounds {vals} must be integers")
            out[key] = {kind: vals}
        else:
            out[key] = value if key == "policy" else _number(value)
    return out


def _train_spec(algo: str, data: Any, where: str) -> dict:
    from train.algorithms import DEFAULT_MIX

    _check_keys(data, TRAIN_KEYS, f"key in {where}")
    ts = data.get("timesteps")
    if not isinstance(ts, int) or isinstance(ts, bool) or ts < 1:
        raise ValueError(f"{where}.timesteps={ts!r} must be an integer >= 1 (the training budget)")
    spec = {
        "timesteps": ts,
        "seeds": _seeds(data.get("seeds", [0]), f"{where}.seeds"),
        "scenarios": [s for s, _ in _scenarios(data.get("scenarios", list(DEFAULT_MIX)),
                                               f"{where}.scenarios")],
        "n_envs": data.get("n_envs"),
        "hyperparams": _hyperparams(algo, data.get("hyperparams"), f"{where}.hyperparams"),
        "num_samples": data.get("num_samples", 1),
        "eval_freq": data.get("eval_freq", 20_000),
        "eval_episodes": data.get("eval_episodes", 1),
        "checkpoint_freq": data.get("checkpoint_freq", 20_000),
        "env_kwargs": _env_kwargs(data.get("env_kwargs"), f"{where}.env_kwargs"),
    }
    for key, lo in (("n_envs", 1), ("num_samples", 1), ("eval_freq", 0), ("eval_episodes", 1),
                    ("checkpoint_freq", 0)):
        v = spec[key]
        if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < lo):
            raise ValueError(f"{where}.{key}={v!r} must be an integer >= {lo}")
    randoms = [k for k, v in spec["hyperparams"].items()
               if isinstance(v, dict) and next(iter(v)) != "grid"]
    if spec["num_samples"] > 1 and not randoms:
        raise ValueError(f"{where}.num_samples={spec['num_samples']} needs a random range "
                         "(choice/uniform/loguniform/randint) to sample; use seeds to repeat")
    return spec


def validate_grid(data: Any, source: str = "grid") -> dict:
    """The grid with defaults filled in; ``ValueError`` naming any bad key or value."""
    from vortex_env.config import unknown_key_error

    if not isinstance(data, Mapping):
        raise ValueError(f"{source}: expected a mapping at the top level, "
                         f"got {type(data).__name__}")
    _check_keys(data, TOP_KEYS, f"key in {source}")
    learned = data.get("learned", "model")
    if learned not in LEARNED_MODES:
        raise unknown_key_error(f"'learned' mode in {source}", str(learned), list(LEARNED_MODES))
    name = data.get("name") or Path(source).stem
    top = _eval_spec(data, source)
    entries = data.get("algorithms")
    if not entries:
        raise ValueError(f"{source}: 'algorithms' must list at least one policy, e.g. [pid]")
    algos = []
    for i, raw in enumerate(_as_list(entries, f"{source}.algorithms")):
        where = f"{source}.algorithms[{i}]"
        entry = {"algo": raw} if isinstance(raw, str) else raw
        _check_keys(entry, ENTRY_KEYS, f"key in {where}")
        algo = entry.get("algo")
        model = entry.get("model")
        if isinstance(algo, str) and algo.endswith(".zip") and model is None:
            algo, model = None, algo  # a model file as shorthand
        if algo is None and model is None:
            raise ValueError(f"{where}: give 'algo' (pid, pid-paper, ppo, sac, residual)")
        if algo is not None and algo not in BUILTIN_POLICIES + LEARNED_ALGOS:
            raise unknown_key_error(f"algorithm in {where}", str(algo),
                                    list(BUILTIN_POLICIES + LEARNED_ALGOS))
        train = entry.get("train")
        if algo in BUILTIN_POLICIES and (model is not None or train is not None):
            raise ValueError(f"{where}: {algo!r} takes no 'model' or 'train'")
        if algo in LEARNED_ALGOS and model is None and train is None:
            raise ValueError(f"{where}: {algo!r} needs a 'model' file or a 'train' budget")
        if model is not None and not isinstance(model, str):
            raise ValueError(f"{where}.model={model!r} must be a file path")
        label = entry.get("name") or algo or Path(model).stem
        if not isinstance(label, str) or not label:
            raise ValueError(f"{where}.name={label!r} must be a non-empty string")
        algos.append({
            "algo": algo, "name": label, "model": model,
            "train": _train_spec(algo or "ppo", train, f"{where}.train") if train else None,
            "evaluate": _eval_spec(entry.get("evaluate") or {}, f"{where}.evaluate", top),
        })
    labels = [a["name"] for a in algos]
    dup = sorted({x for x in labels if labels.count(x) > 1})
    if dup:
        raise ValueError(f"{source}: policy name(s) {dup} appear twice; set 'name' to tell "
                         "the entries apart")
    for a in algos:
        if a["evaluate"]["scenarios"] is None:
            raise ValueError(f"{source}: no 'scenarios' to evaluate {a['name']!r} on")
    metrics = list(_as_list(data.get("metrics", list(SUMMARY_METRICS)), f"{source}.metrics"))
    known = metric_names()
    for m in metrics:
        if m not in known:
            raise unknown_key_error(f"metric in {source}.metrics", str(m), known)
    seed = data.get("sample_seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise ValueError(f"{source}.sample_seed={seed!r} must be an integer")
    out = data.get("out")
    if out is not None and not isinstance(out, str):
        raise ValueError(f"{source}.out={out!r} must be a folder path")
    return {"name": str(name), "description": str(data.get("description", "")), "out": out,
            "learned": learned, "sample_seed": seed, "metrics": metrics, "algorithms": algos,
            "source": source}


def metric_names() -> list[str]:
    """The metric keys of ``results.json`` records (from ``train.evaluate.episode_metrics``)."""
    from train.evaluate import TRACE_KEYS, Trace, episode_metrics

    trace = Trace({k: [0.0] for k in TRACE_KEYS})
    return list(episode_metrics(trace, {"coverage": 0.0, "energy": 0.0}, None, True, 0.0))


def resolve_grid_path(grid: str | Path) -> Path:
    """A grid file, or the name of a shipped one (``tiny``, ``paper_comparison``)."""
    path = Path(grid)
    if path.is_file():
        return path
    shipped = GRID_DIR / f"{grid}.yaml"
    if shipped.is_file():
        return shipped
    names = sorted(p.stem for p in GRID_DIR.glob("*.yaml"))
    raise ValueError(f"--grid {str(grid)!r}: no such file (shipped grids: {names})")


def load_grid(grid: str | Path | Mapping) -> dict:
    """Read (a path, a shipped grid's name, or an already-parsed mapping) and validate."""
    if isinstance(grid, Mapping):
        return validate_grid(grid)
    path = resolve_grid_path(grid)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML: {exc}") from exc
    return validate_grid(data, str(path))


# ====================================================================== expansion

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

    A learned entry with a ``model`` uses that file in mode ``model`` (a missing file is an
    error naming it); in mode ``train``, or with no ``model``, it is trained with its budget.
    """
    from train.algorithms import load_hyperparams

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
            else:
                kind, spec = "model", a["model"]
                if not Path(spec).is_file():
                    hint = (f"; or train it with --learned train (budget "
                            f"{a['train']['timesteps']} steps)" if a["train"] else "")
                    raise ValueError(f"{where}: model file {spec!r} does not exist (relative "
                                     f"to {Path.cwd()}){hint}")
                source = {"kind": "model", "file": Path(spec).name, "sha256": model_digest(spec)}
            for scenario, env_kwargs, axes, seed in combos:
                key = {"format": CELL_FORMAT, "policy": a["name"], "source": source,
                       "scenario": scenario, "env_kwargs": env_kwargs, "seed": seed,
                       "episodes": 1}
                h = config_hash(key)
                info = {"hash": h, "source": kind, **axes, "env_kwargs": env_kwargs}
                if kind == "model":
                    info["model"] = spec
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
    for f in sorted((run / "monitor").glob("*.monitor.csv")):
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
    except Exception:  # absent, or being written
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
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)  # works with runtime_env working_dir too
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    env.setdefault("OMP_NUM_THREADS", "1")  # a small MLP: one thread is fastest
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
        vals = [_float(r["metrics"].get(m)) for r in summary]
        vals = [v for v in vals if not math.isnan(v)]
        if vals:
            final[f"eval_{m}_mean"] = float(np.mean(vals))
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
        ray.init(address=address, **kwargs)
    else:
        ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, **kwargs)
    return True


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
                f"{_kw(c.env_kwargs)} {elapsed:.1f} s")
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
    "trials"}``; ``executed`` counts the cells run now (0 when everything was done).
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
    if dry_run:
        log(f"{g['name']}: {n} cells ({len(done_before)} done), {len(plan.trials)} trial(s) "
            f"({len(trials)} to run); out {out}")
        for c in todo:
            log(f"  todo {c.hash} {c.policy} {c.scenario} seed {c.seed} {_kw(c.env_kwargs)}")
        return {"out": str(out), "cells": n, "done_before": len(done_before), "executed": 0,
                "failed": 0, "records": [], "summary": "", "trials": len(trials)}
    if not todo:
        log(f"all {n} cells are done; nothing to run ({out})")
    else:
        log(f"{g['name']}: {n} cells, {len(done_before)} done, running {len(tasks)} as Ray "
            f"tasks and {len(todo) - len(tasks)} in {len(trials)} training trial(s); out {out}")
        ray = import_ray(tune=bool(trials))
        cells_dir.mkdir(parents=True, exist_ok=True)
        (out / "grid.yaml").write_text(Path(g["source"]).read_text()
                                       if Path(g["source"]).is_file() else
                                       yaml.safe_dump(canonical(g), sort_keys=False))
        started = init_ray(address, num_cpus, working_dir)
        try:
            if tasks:
                d, f = _run_tasks(ray, tasks, cells_dir, log)
                executed, failed = executed + d, failed + f
            if trials:
                d, f = _run_trials(ray, trials, out, argv or ["sweep"], log, verbose)
                executed, failed = executed + d, failed + f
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
            "failed": failed, "records": records, "summary": summary, "trials": len(trials)}


def merge(plan: Plan, cells_dir: Path) -> list[dict]:
    """The records of the plan's finished cells, in grid order."""
    records = []
    for c in plan.cells:
        data = read_cell(cells_dir, c)
        if data is not None:
            records += data["records"]
    return records


# ====================================================================== outputs

def _float(v: Any) -> float:
    return math.nan if v is None else float(v)


def _kw(kw: Mapping) -> str:
    return ", ".join(f"{k}={v}" for k, v in sorted(kw.items()))


def t95(n: int) -> float:
    """Two-sided 95 % Student t quantile for ``n`` samples (n >= 2)."""
    df = n - 1
    return T95[df - 1] if df <= 30 else 1.96 + (T95[-1] - 1.96) * 30 / df


def stats(values: list) -> dict[str, float]:
    """n, mean, std (ddof 1) and the 95 % t interval of the mean, NaN/None ignored."""
    x = np.array([_float(v) for v in values])
    x = x[np.isfinite(x)]
    n = int(x.size)
    if n == 0:
        return {"n": 0, "mean": math.nan, "std": math.nan, "lo": math.nan, "hi": math.nan}
    mean = float(x.mean())
    std = float(x.std(ddof=1)) if n > 1 else 0.0
    half = t95(n) * std / math.sqrt(n) if n > 1 else math.nan
    return {"n": n, "mean": mean, "std": std, "lo": mean - half, "hi": mean + half}


def group_records(records: list[dict], order: list[str] | None = None
                  ) -> list[tuple[tuple[str, str, str], list[dict]]]:
    """Records by (policy, scenario, overrides), over seeds, sorted by scenario, cell, policy."""
    groups: dict[tuple[str, str, str], list[dict]] = {}
    for r in records:
        kw = _kw((r.get("cell") or {}).get("env_kwargs") or {})
        groups.setdefault((r["policy"], r["scenario"], kw), []).append(r)
    rank = {p: i for i, p in enumerate(order or [])}

    def key(item):
        (pol, sc, kw), _ = item
        return (sc, kw, rank.get(pol.split("[")[0], len(rank)), pol)

    return sorted(groups.items(), key=key)


def summary_table(records: list[dict], metrics: list[str], order: list[str] | None = None) -> str:
    """Markdown: one row per group, each metric as ``mean ± std [95 % interval]``."""
    from train.report import COMPARE_COLUMNS

    fmts = {m: f for _, m, f in COMPARE_COLUMNS}
    groups = group_records(records, order)
    show_cell = any(kw for (_, _, kw), _ in groups)
    head = ["policy", "scenario", *(["overrides"] if show_cell else []), "n", *metrics]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (pol, sc, kw), recs in groups:
        row = [pol, sc, *([kw or "—"] if show_cell else []), str(len(recs))]
        for m in metrics:
            s = stats([r["metrics"].get(m) for r in recs])
            f = fmts.get(m, "{:.3g}")
            if s["n"] == 0:
                row.append("—")
                continue
            text = f.format(s["mean"])
            if s["n"] > 1:
                text += (f" ± {f.format(s['std'])} "
                         f"[{f.format(s['lo'])}, {f.format(s['hi'])}]")
            if s["n"] < len(recs):  # some episodes have no value (e.g. never on a scan line)
                text += f" (n={s['n']})"
            row.append(text)
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def plot_metric(records: list[dict], metric: str, path: Path, order: list[str] | None = None
                ) -> Path:
    """Bar chart: mean per (scenario, overrides) group, one bar per policy, 95 % CI whiskers."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    groups = group_records(records, order)
    xs = list(dict.fromkeys((sc, kw) for (_, sc, kw), _ in groups))
    pols = list(dict.fromkeys(p for (p, _, _), _ in groups))
    width = 0.8 / max(1, len(pols))
    fig = Figure(figsize=(max(6.0, 1.2 * len(xs) * max(1, len(pols)) ** 0.5 + 2), 4.2))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    data = {(p, sc, kw): recs for (p, sc, kw), recs in groups}
    for j, p in enumerate(pols):
        means, errs, pos = [], [], []
        for i, x in enumerate(xs):
            recs = data.get((p, *x))
            if not recs:
                continue
            s = stats([r["metrics"].get(metric) for r in recs])
            means.append(s["mean"])
            errs.append(0.0 if math.isnan(s["hi"]) else s["hi"] - s["mean"])
            pos.append(i + (j - (len(pols) - 1) / 2) * width)
        ax.bar(pos, means, width, yerr=errs, capsize=3, label=p)
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels([sc + (f"\n{kw}" if kw else "") for sc, kw in xs], fontsize=7,
                       rotation=15 if len(xs) > 3 else 0)
    ax.set_ylabel(metric)
    ax.set_title(f"{metric}: mean and 95 % interval over seeds")
    ax.legend(fontsize=7)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    return path


def write_csv(records: list[dict], path: Path) -> Path:
    """``results.csv``: policy, scenario, seed, the cell's overrides, then every metric."""
    keys: list[str] = []
    for r in records:
        keys += [k for k in r["metrics"] if k not in keys]
    cell_cols = ["source", "inclination_deg", "area_yaw_deg", "tether", "train_seed"]
    with Path(path).open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "scenario", "seed", *cell_cols, "env_kwargs", "hash", *keys])
        for r in records:
            c = r.get("cell") or {}
            w.writerow([r["policy"], r["scenario"], r["seed"], *(c.get(k) for k in cell_cols),
                        json.dumps(c.get("env_kwargs") or {}, sort_keys=True), c.get("hash"),
                        *(r["metrics"].get(k) for k in keys)])
    return Path(path)


def write_outputs(records: list[dict], out: Path, metrics: list[str],
                  order: list[str] | None = None) -> str:
    """results.json, results.csv, summary.md, plots/<metric>.png; returns the summary."""
    from train.evaluate import write_results

    write_results(records, out)
    write_csv(records, out / "results.csv")
    table = summary_table(records, metrics, order)
    n_seeds = len({(r["seed"], (r.get("cell") or {}).get("train_seed")) for r in records})
    text = (f"# Sweep summary\n\n{len(records)} episodes; mean ± std [95 % t interval of the "
            f"mean] over seeds (n per row; {n_seeds} distinct seeds).\n\n{table}\n")
    (out / "summary.md").write_text(text)
    for m in metrics:
        plot_metric(records, m, out / "plots" / f"{m}.png", order)
    return table


# ====================================================================== command line

def add_arguments(p: argparse.ArgumentParser) -> None:
    """The ``python -m train sweep`` options."""
    p.add_argument("--grid", required=True, metavar="FILE",
                   help="YAML grid, or a shipped one's name (tiny, paper_comparison)")
    p.add_argument("--out", help="output folder (default: the grid's 'out', else "
                                 "runs/sweeps/<name>)")
    p.add_argument("--address", help="Ray cluster to join, e.g. HEAD:6379 or auto "
                                     "(default: $RAY_ADDRESS, else a local instance)")
    p.add_argument("--num-cpus", type=int, default=None,
                   help="CPUs of the local instance (default: all)")
    p.add_argument("--learned", choices=LEARNED_MODES, default=None,
                   help="model: evaluate the grid's model files; train: train them with the "
                        "grid's budget (default: the grid's 'learned')")
    p.add_argument("--working-dir", metavar="DIR",
                   help="ship DIR to the workers as Ray runtime_env working_dir")
    p.add_argument("--dry-run", action="store_true", help="list the cells to run, run nothing")
    p.add_argument("--quiet", action="store_true", help="less Ray Tune output")


def cli(a: argparse.Namespace, parser: argparse.ArgumentParser | None = None,
        argv: list[str] | None = None) -> int:
    """Run ``python -m train sweep`` from parsed arguments; exit code 1 if any cell failed."""
    try:
        res = run_sweep(a.grid, a.out, address=a.address, num_cpus=a.num_cpus,
                        learned=a.learned, working_dir=a.working_dir, dry_run=a.dry_run,
                        verbose=0 if a.quiet else 1,
                        argv=argv or ["sweep", "--grid", str(a.grid)])
    except RayMissing as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:
        if parser is not None:
            parser.error(str(exc))
        raise
    return 1 if res["failed"] else 0


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--train-trial":
        sys.exit(_train_trial_main(sys.argv[1:]))
    ap = argparse.ArgumentParser(prog="python -m train.sweep", description=__doc__.splitlines()[0])
    add_arguments(ap)
    sys.exit(cli(ap.parse_args(), ap))
