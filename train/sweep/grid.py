"""Sweep grids: constants, config hashing, validation and loading of the YAML grid."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from train.policies import BUILTIN_POLICIES  # every named policy: 'pid', 'pursuit', ...

GRID_DIR = Path(__file__).resolve().parent.parent / "grids"
INSTALL_HINT = ('Ray is needed for sweeps; install it with: '
                'pip install -c constraints.txt -e ".[sweep]"')
#: bump when the meaning of a cell's key changes (invalidates stored cells)
CELL_FORMAT = 1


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
        if not isinstance(start, int) or isinstance(start, bool) or start < 0:
            raise ValueError(f"{where}.start={start!r} must be an integer >= 0")
        if not isinstance(count, int) or isinstance(count, bool) or count < 1:
            raise ValueError(f"{where}.count={count!r} must be an integer >= 1")
        return list(range(start, start + count))
    seeds = _as_list(value, where)
    for s in seeds:
        if not isinstance(s, int) or isinstance(s, bool) or s < 0:
            raise ValueError(f"{where}: seed {s!r} must be an integer >= 0")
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


def _training_scenarios(value: Any, where: str) -> list[str]:
    """Preset names of a training mix; per-preset overrides are an error here (the mix takes
    ``train.env_kwargs``, kept over every preset)."""
    out = []
    for name, overrides in _scenarios(value, where):
        if overrides:
            raise ValueError(f"{where}: {name}: {overrides}: a training mix takes no per-preset "
                             "overrides; use train.env_kwargs (kept over every preset)")
        out.append(name)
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
    if base is not None:  # an entry's evaluate: only the evaluation keys (top: checked above)
        _check_keys(data, EVAL_KEYS, where)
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
    from train.recipes import NON_ALGO_KEYS, PPO_KEYS, SAC_KEYS, check_hyperparam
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
            # each value a trial can get (grid/choice), or the range's ends, as the YAML file's
            for v in (vals if kind in ("grid", "choice") else vals[:2]):
                check_hyperparam(f"{where}.{key}.{kind}", key, v)
            out[key] = {kind: vals}
        else:
            out[key] = value if key == "policy" else _number(value)
            check_hyperparam(where, key, out[key])  # the hyperparameter file's checks, up front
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
        "scenarios": _training_scenarios(data.get("scenarios", list(DEFAULT_MIX)),
                                         f"{where}.scenarios"),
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
    if not isinstance(name, str):
        raise ValueError(f"{source}: name={name!r} must be a string (the output folder's name)")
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
            raise ValueError(f"{where}.model={model!r} must be a file path or a shipped "
                             "model's name")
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
