"""Figures with matplotlib (Agg): learning curves and the paper's Fig. 7/8 layout for any policy."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def learning_curve(timesteps: np.ndarray, returns: np.ndarray, pid_level: float | None,
                   path: str | Path, dpi: int = 100) -> Path:
    """Evaluation return against training steps (mean ± std over episodes), PID level dashed."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    r = np.atleast_2d(np.asarray(returns, dtype=float))
    mean, std = r.mean(axis=1), r.std(axis=1)
    ax.plot(timesteps, mean, label="PPO (evaluation)")
    ax.fill_between(timesteps, mean - std, mean + std, alpha=0.2)
    if pid_level is not None:
        ax.axhline(pid_level, color="k", ls="--", label="PID (same scenarios)")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def paper_figure(traces: Mapping[str, object], scenario: str, path: str | Path,
                 dpi: int = 100) -> Path:
    """Fig. 7/8 layout: path in x-y (reference vs actual), and the time responses of heading
    error, speed with v_ref, F_VA with F_ref, and throttle. ``traces``: policy name -> Trace
    (several policies are overlaid)."""
    plt = _plt()
    fig = plt.figure(figsize=(10, 6.5))
    gs = fig.add_gridspec(4, 2, width_ratios=(1.1, 1.0))
    ax_xy = fig.add_subplot(gs[:, 0])
    axes = [fig.add_subplot(gs[i, 1]) for i in range(4)]
    for k, (name, tr) in enumerate(traces.items()):
        t = tr.array("time")
        if k == 0:
            ax_xy.plot(tr.array("ref_x"), tr.array("ref_y"), "k--", lw=1, label="reference")
            axes[1].plot(t, tr.array("v_ref"), "k--", lw=1, label="v_ref")
            axes[2].plot(t, tr.array("adhesion_ref"), "k--", lw=1, label="F_ref")
        ax_xy.plot(tr.array("x"), tr.array("y"), lw=1.2, label=name)
        axes[0].plot(t, tr.array("heading_error"), lw=0.8, label=name)
        axes[1].plot(t, np.abs(tr.array("speed")), lw=0.8, label=name)
        axes[2].plot(t, tr.array("adhesion_force"), lw=0.8, label=f"F_VA {name}")
        axes[3].plot(t, tr.array("throttle"), lw=0.8, label=name)
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.set_xlabel("x [m]")
    ax_xy.set_ylabel("y [m]")
    ax_xy.set_title(scenario)
    ax_xy.legend(fontsize=8)
    ax_xy.grid(alpha=0.3)
    for ax, label in zip(axes, ("e_δ [rad]", "|v| [m/s]", "F [N]", "throttle [-]")):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def paper_figures(all_traces: Mapping[tuple[str, str], Sequence], out: str | Path,
                  dpi: int = 100) -> list[Path]:
    """One figure per (scenario, policy) from each first episode, plus one overlay per scenario
    when several policies ran."""
    out = Path(out)
    files = []
    by_scenario: dict[str, dict[str, object]] = {}
    for (policy, scenario), traces in all_traces.items():
        if not traces:
            continue
        files.append(paper_figure({policy: traces[0]}, scenario,
                                  out / f"{scenario}_{policy}.png", dpi))
        by_scenario.setdefault(scenario, {})[policy] = traces[0]
    for scenario, traces in by_scenario.items():
        if len(traces) > 1:
            files.append(paper_figure(traces, scenario, out / f"{scenario}_compare.png", dpi))
    return files
