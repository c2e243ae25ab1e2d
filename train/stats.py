"""Statistics for ``compare``: a 95 % percentile-bootstrap interval of the mean over episodes,
and, for several models of one recipe (training seeds), the interquartile mean over (model,
preset) scores with a stratified-bootstrap interval (rliable).

A recipe is given to ``compare`` as ``--policies NAME=MODEL1,MODEL2,...``: the models are
evaluated on the same seeds, their records carry ``"policy": NAME`` and ``"model": path``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

#: bootstrap resamples, the interval's level, and the generator's seed (fixed: the same
#: records give the same table)
N_BOOT = 10_000
LEVEL = 0.95
BOOT_SEED = 0
#: the metrics the interval tables show: (header, metric key, format)
INTERVAL_METRICS = (("success", "success", "{:.2f}"),
                    ("ct_rms_mm", "rms_cross_track_scan_mm", "{:.3f}"),
                    ("return", "return", "{:.1f}"))


def bootstrap_ci(values: Sequence[float], n_boot: int = N_BOOT, level: float = LEVEL,
                 seed: int = BOOT_SEED,
                 statistic: Callable[..., np.ndarray] = np.mean) -> tuple[float, float, float]:
    """``(statistic, lo, hi)``: the statistic of ``values`` and its percentile-bootstrap
    interval (``n_boot`` resamples with replacement, drawn by ``default_rng(seed)``); NaN
    values are dropped; an empty sample gives NaNs, one value a zero-width interval."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"level={level!r} is out of range; allowed (0, 1)")
    if n_boot < 1:
        raise ValueError(f"n_boot={n_boot!r} is out of range; allowed >= 1")
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return math.nan, math.nan, math.nan
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(n_boot, x.size))
    stats = statistic(x[idx], axis=1)
    lo, hi = np.percentile(stats, [50 * (1 - level), 50 * (1 + level)])
    return float(statistic(x)), float(lo), float(hi)


def iqm(scores: np.ndarray) -> float:
    """The interquartile mean of all entries (rliable's: the mean of the middle 50 %)."""
    from rliable import metrics

    return float(metrics.aggregate_iqm(np.asarray(scores, dtype=float)))


def iqm_ci(scores: np.ndarray, reps: int = N_BOOT, level: float = LEVEL,
           seed: int = BOOT_SEED) -> tuple[float, float, float]:
    """``(IQM, lo, hi)`` of a ``(runs, tasks)`` score matrix (runs: training seeds; tasks:
    presets) with rliable's stratified bootstrap (runs resampled within each task)."""
    from rliable import library as rly
    from rliable import metrics

    s = np.asarray(scores, dtype=float)
    if s.ndim != 2 or s.shape[0] < 1 or s.shape[1] < 1:
        raise ValueError(f"scores of shape {s.shape}: expected (runs >= 1, tasks >= 1)")
    with warnings.catch_warnings():  # arch's notice that RandomState is deprecated
        warnings.simplefilter("ignore", FutureWarning)
        point, ci = rly.get_interval_estimates(
            {"x": s}, lambda m: np.array([metrics.aggregate_iqm(m)]), reps=reps,
            confidence_interval_size=level, random_state=np.random.RandomState(seed))
    return float(point["x"][0]), float(ci["x"][0, 0]), float(ci["x"][1, 0])


def parse_recipe(spec: str) -> tuple[str, list[str]] | None:
    """``NAME=MODEL1,MODEL2,...`` -> ``(NAME, [MODEL1, ...])``; None for a plain policy spec.
    A recipe without a name or a model is a ``ValueError`` naming it."""
    if "=" not in spec:
        return None
    name, _, models = spec.partition("=")
    paths = [m for m in models.split(",") if m]
    if not name or not paths:
        raise ValueError(f"--policies {spec!r}: a recipe is NAME=MODEL1,MODEL2,... (a name "
                         "and at least one model file)")
    return name, paths


def expand_policies(specs: Sequence[str]) -> list[tuple[str, str | None]]:
    """``(policy spec, recipe name or None)`` per model to evaluate, recipes expanded."""
    out: list[tuple[str, str | None]] = []
    for spec in specs:
        recipe = parse_recipe(spec)
        if recipe is None:
            out.append((spec, None))
        else:
            out += [(path, recipe[0]) for path in recipe[1]]
    return out


def _cell(values: np.ndarray, fmt: str) -> str:
    mean, lo, hi = bootstrap_ci(values)
    if not math.isfinite(mean):
        return "—"
    return f"{fmt.format(mean)} [{fmt.format(lo)}, {fmt.format(hi)}]"


def _metric(records: Sequence[dict], key: str) -> np.ndarray:
    return np.array([float(r["metrics"][key]) if r["metrics"].get(key) is not None
                     else math.nan for r in records])


def interval_table(records: Sequence[dict]) -> str:
    """Markdown: per (policy, scenario), each ``INTERVAL_METRICS`` mean with its 95 %
    bootstrap interval over the episodes (a recipe's: over all its models' episodes)."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in records:
        groups.setdefault((r["policy"], r["scenario"]), []).append(r)
    head = ("| policy | scenario | episodes | "
            + " | ".join(f"{h} mean [95 % CI]" for h, _, _ in INTERVAL_METRICS) + " |")
    lines = [head, "|" + "---|" * (3 + len(INTERVAL_METRICS))]
    for (pol, sc), recs in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        cells = [_cell(_metric(recs, key), fmt) for _, key, fmt in INTERVAL_METRICS]
        lines.append(f"| {pol} | {sc} | {len(recs)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def recipe_scores(records: Sequence[dict], recipe: str, key: str
                  ) -> tuple[np.ndarray, list[str], list[str]]:
    """``(scores (models, presets), models, presets)``: each model's mean of ``key`` over its
    episodes on each preset, for the records of ``recipe`` (with a ``model`` entry)."""
    recs = [r for r in records if r["policy"] == recipe and "model" in r]
    models = sorted({r["model"] for r in recs})
    presets = sorted({r["scenario"] for r in recs})
    s = np.full((len(models), len(presets)), math.nan)
    for i, m in enumerate(models):
        for j, p in enumerate(presets):
            v = _metric([r for r in recs if r["model"] == m and r["scenario"] == p], key)
            if np.isfinite(v).any():
                s[i, j] = float(np.nanmean(v))
    return s, models, presets


def recipe_table(records: Sequence[dict]) -> str:
    """Markdown: per recipe (several models), each metric's IQM over (model, preset) scores
    with rliable's stratified-bootstrap 95 % interval; '' when no record is of a recipe."""
    recipes = sorted({r["policy"] for r in records if "model" in r})
    if not recipes:
        return ""
    lines = ["| recipe | models | presets | "
             + " | ".join(f"{h} IQM [95 % CI]" for h, _, _ in INTERVAL_METRICS) + " |",
             "|" + "---|" * (3 + len(INTERVAL_METRICS))]
    for name in recipes:
        cells = []
        for _, key, fmt in INTERVAL_METRICS:
            s, models, presets = recipe_scores(records, name, key)
            s = s[:, np.isfinite(s).all(axis=0)]  # presets every model has a score on
            if s.size == 0:
                cells.append("—")
                continue
            point, lo, hi = iqm_ci(s)
            cells.append(f"{fmt.format(point)} [{fmt.format(lo)}, {fmt.format(hi)}]")
        lines.append(f"| {name} | {len(models)} | {len(presets)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def check_recipe_models(entries: Sequence[tuple[str, str | None]]) -> None:
    """Every model of a recipe is a file (checked before any episode runs)."""
    from train.action_repeat import split_decision_rate

    for spec, recipe in entries:
        if recipe is not None and not Path(split_decision_rate(spec)[0]).is_file():
            raise ValueError(f"--policies {recipe}=...: {spec!r} is not a model file")
