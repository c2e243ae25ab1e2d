"""Merging finished cells: summary statistics, tables, plots and result files."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from train.sweep.grid import T95
from train.sweep.keys import as_float, kw_text
from train.sweep.plan import Plan, read_cell


def merge(plan: Plan, cells_dir: Path) -> list[dict]:
    """The records of the plan's finished cells, in grid order."""
    records = []
    for c in plan.cells:
        data = read_cell(cells_dir, c)
        if data is not None:
            records += data["records"]
    return records


# ====================================================================== outputs

def t95(n: int) -> float:
    """Two-sided 95 % Student t quantile for ``n`` samples (n >= 2)."""
    df = n - 1
    return T95[df - 1] if df <= 30 else 1.96 + (T95[-1] - 1.96) * 30 / df


def stats(values: list) -> dict[str, float]:
    """n, mean, std (ddof 1) and the 95 % t interval of the mean, NaN/None ignored."""
    x = np.array([as_float(v) for v in values])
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
        kw = kw_text((r.get("cell") or {}).get("env_kwargs") or {})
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
