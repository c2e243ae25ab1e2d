"""Figures with matplotlib (Agg): learning curves and the paper's Fig. 7/8 layout for any policy.

Every figure is saved at exactly ``figsize * dpi`` pixels (no ``bbox_inches="tight"``; the layout
engine fits the axes inside the figure instead).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

#: size of the learning-curve figure and of the paper figure [in]
LEARNING_FIGSIZE = (6.4, 3.8)
PAPER_FIGSIZE = (10.0, 8.0)
#: below this height/width ratio of the path's bounding box the x-y plot is stretched in y
#: (a sawtooth strip of 1.5 x 0.05 m would otherwise be a line) [-]
MIN_EQUAL_ASPECT = 0.15
#: colour of the reference curves and the shading of scan intervals
REF_COLOUR, SCAN_SHADE = "0.15", "#dbe8f7"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str | Path, dpi: int) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)  # no bbox_inches="tight": pixels = figsize * dpi
    _plt().close(fig)
    return path


def learning_curve(timesteps: np.ndarray, returns: np.ndarray, pid_level: float | None,
                   path: str | Path, dpi: int = 100) -> Path:
    """Evaluation return against training steps (mean ± std over episodes), PID level dashed."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=LEARNING_FIGSIZE, layout="constrained")
    t = np.asarray(timesteps, dtype=float)
    r = np.asarray(returns, dtype=float)
    if r.ndim == 1:
        r = r[:, None]
    mean, std = r.mean(axis=1), r.std(axis=1)
    ax.plot(t, mean, color="C0", marker="o", ms=3, label="PPO (evaluation mean ± std)")
    ax.fill_between(t, mean - std, mean + std, color="C0", alpha=0.2, lw=0)
    if pid_level is not None:
        ax.axhline(pid_level, color="k", ls="--", lw=1.2, label="PID (same scenarios)")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return")
    ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 4))
    ax.legend(loc="best", fontsize=9)
    ax.grid(alpha=0.3)
    return _save(fig, path, dpi)


def _scan_spans(t: np.ndarray, scan: np.ndarray) -> list[tuple[float, float]]:
    """Time intervals [s] where ``scan`` is True."""
    if not len(t):
        return []
    s = np.asarray(scan, dtype=bool).astype(np.int8)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], s, [0]])))
    return [(float(t[a]), float(t[min(b, len(t)) - 1])) for a, b in zip(edges[::2], edges[1::2],
                                                                         strict=True)]


def _summary(tr) -> str:
    """Short metrics of a trace for its legend label."""
    scan = tr.array("scan").astype(bool)
    ct = tr.array("cross_track_error")
    if scan.any():
        return f"max cross-track on scan {1000 * ct[scan].max():.1f} mm"
    return f"max cross-track {1000 * ct.max():.1f} mm"


def paper_figure(traces: Mapping[str, object], scenario: str, path: str | Path,
                 dpi: int = 100) -> Path:
    """Fig. 7/8 layout: path in x-y (reference vs actual), and the time responses of heading
    error, speed with v_ref, F_VA with F_ref, and throttle. ``traces``: policy name -> Trace
    (several policies are overlaid). Scan intervals (of the longest trace) are shaded."""
    plt = _plt()
    fig = plt.figure(figsize=PAPER_FIGSIZE, layout="constrained")
    gs = fig.add_gridspec(3, 2, height_ratios=(1.15, 1.0, 1.0))
    ax_xy = fig.add_subplot(gs[0, :])
    ax_e = fig.add_subplot(gs[1, 0])
    ax_v = fig.add_subplot(gs[1, 1], sharex=ax_e)
    ax_f = fig.add_subplot(gs[2, 0], sharex=ax_e)
    ax_t = fig.add_subplot(gs[2, 1], sharex=ax_e)
    times = [ax_e, ax_v, ax_f, ax_t]
    several = len(traces) > 1
    lw = 0.8 if several else 0.9
    # the reference and scan shading from the longest episode (one that ended early has only
    # the start of them); later policies dashed/dotted, so that an overlaid curve stays visible
    longest = max(traces, key=lambda n: len(traces[n].array("time")))
    styles = ("-", "--", ":", "-.")
    for k, (name, tr) in enumerate(traces.items()):
        colour, ls = f"C{k}", styles[k % len(styles)]
        t = tr.array("time")
        if name == longest:
            for a, b in _scan_spans(t, tr.array("scan")):
                for ax in times:
                    ax.axvspan(a, b, color=SCAN_SHADE, lw=0, zorder=0)
            ax_xy.plot(tr.array("ref_x"), tr.array("ref_y"), color=REF_COLOUR, ls="--", lw=1.0,
                       label="reference", zorder=3)
            ax_xy.plot(tr.array("ref_x")[:1], tr.array("ref_y")[:1], "o", color=REF_COLOUR,
                       ms=5, mfc="white", zorder=4, label="start")
            ax_v.plot(t, tr.array("v_ref"), color=REF_COLOUR, lw=1.0, label="v_ref", zorder=3)
            ax_f.plot(t, tr.array("adhesion_ref"), color=REF_COLOUR, lw=0.7, label="F_ref",
                      zorder=1)
        label = f"{name} ({_summary(tr)})"
        ax_xy.plot(tr.array("x"), tr.array("y"), color=colour, lw=1.3, ls=ls, label=label,
                   zorder=2)
        ax_e.plot(t, tr.array("heading_error"), color=colour, lw=lw, ls=ls, label=name)
        ax_v.plot(t, np.abs(tr.array("speed")), color=colour, lw=lw, ls=ls, label=f"|v| {name}")
        ax_f.plot(t, tr.array("adhesion_force"), color=colour, lw=0.7, ls=ls, alpha=0.8,
                  label=f"F_VA {name}", zorder=2)
        ax_t.plot(t, tr.array("throttle"), color=colour, lw=lw, ls=ls, label=name)
    _xy_limits(ax_xy, traces)
    ax_xy.set_xlabel("x [m]")
    ax_xy.set_ylabel("y [m]")
    fig.suptitle(f"{scenario}: " + " vs ".join(traces), fontsize=12)
    ax_xy.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3,
                 frameon=False)
    ax_xy.grid(alpha=0.3)
    for ax, title, ylabel in ((ax_e, "heading error", "e_δ [rad]"),
                              (ax_v, "speed", "v [m/s]"),
                              (ax_f, "adhesion force", "F [N]"),
                              (ax_t, "throttle", "T [-]")):
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.margins(x=0.01)
        if ax is not ax_e or several:
            ax.legend(fontsize=7, loc="upper right", framealpha=0.9)
    for ax in (ax_f, ax_t):
        ax.set_xlabel("time [s]  (shaded: scan segments)")
    return _save(fig, path, dpi)


def _xy_limits(ax, traces: Mapping[str, object]) -> None:
    """Equal axes, unless the path is a thin strip: then y is stretched and the title says so."""
    xs = np.concatenate([np.r_[tr.array("x"), tr.array("ref_x")] for tr in traces.values()])
    ys = np.concatenate([np.r_[tr.array("y"), tr.array("ref_y")] for tr in traces.values()])
    x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
    dx, dy = max(x1 - x0, 1e-6), max(y1 - y0, 1e-6)
    if MIN_EQUAL_ASPECT <= dy / dx <= 1.0 / MIN_EQUAL_ASPECT:
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(x0 - 0.04 * dx, x1 + 0.04 * dx)
        ax.set_ylim(y0 - 0.08 * dy, y1 + 0.08 * dy)
        return
    if dy < dx:  # a wide, thin strip: y stretched
        pad = 0.35 * dy + 0.005
        ax.set_xlim(x0 - 0.03 * dx, x1 + 0.03 * dx)
        ax.set_ylim(y0 - pad, y1 + pad)
        note = "y axis stretched (not to scale)"
    else:  # a tall, thin one (e.g. a rotated area): x stretched
        pad = 0.35 * dx + 0.005
        ax.set_xlim(x0 - pad, x1 + pad)
        ax.set_ylim(y0 - 0.03 * dy, y1 + 0.03 * dy)
        note = "x axis stretched (not to scale)"
    ax.text(0.005, 0.03, note, transform=ax.transAxes, fontsize=7, color="0.4")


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


def run_curve(run: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """``(wall time [s], mean evaluation return)`` at each periodic evaluation of a run folder.

    The time of an evaluation at ``T`` steps is read from the run's monitor logs (the wall time
    [s] at which the envs' finished episodes add up to ``T`` steps); for a run without them, or
    resumed over several sessions, it is ``T`` over the run's mean fps (``model.json``).
    """
    import json

    run = Path(run)
    with np.load(run / "evaluations.npz") as e:
        steps = np.asarray(e["timesteps"], dtype=float)
        returns = np.asarray(e["results"], dtype=float).reshape(len(steps), -1).mean(axis=1)
    sessions = sorted(p for p in (run / "monitor").glob("session*") if p.is_dir())
    if len(sessions) == 1:
        ends = []
        for f in sessions[0].glob("*.monitor.csv"):
            rows = np.atleast_2d(np.loadtxt(f, delimiter=",", skiprows=2, usecols=(1, 2),
                                            ndmin=2))
            ends += rows.tolist()
        if ends:
            ends.sort(key=lambda r: r[1])  # by wall time [s]
            cum = np.cumsum([r[0] for r in ends])
            t = np.array([r[1] for r in ends])
            return np.interp(steps, np.r_[0.0, cum], np.r_[0.0, t]), returns
    record = json.loads((run / "model.json").read_text())
    fps = float(record["timesteps"]) / max(float(record["wall_time_s"]), 1e-9)
    return steps / fps, returns


def wallclock_curves(groups: Mapping[str, Sequence[str | Path]], pid_level: float | None,
                     path: str | Path | None = None, dpi: int = 100):
    """Evaluation return against wall-clock time: one line per algorithm (``groups``: name ->
    run folders, one per training seed), the mean over its seeds, shaded between the lowest and
    the highest seed, on a common time grid up to the shortest run; the PID's level dashed.
    Saved to ``path`` (returned), or, without one, the figure returned (open)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=LEARNING_FIGSIZE, layout="constrained")
    for k, (name, runs) in enumerate(groups.items()):
        if not runs:
            raise ValueError(f"algorithm {name!r}: no run folders")
        curves = [run_curve(r) for r in runs]
        end = min(float(t[-1]) for t, _ in curves)
        grid = np.linspace(0.0, end, 50) if end > 0 else np.zeros(1)
        ys = np.array([np.interp(grid, t, y) for t, y in curves])  # flat before the first point
        colour = f"C{k}"
        ax.plot(grid / 60.0, ys.mean(axis=0), color=colour, lw=1.5,
                label=f"{name} ({len(runs)} seed{'s' if len(runs) > 1 else ''})")
        ax.fill_between(grid / 60.0, ys.min(axis=0), ys.max(axis=0), color=colour, alpha=0.2,
                        lw=0)
    if pid_level is not None:
        ax.axhline(pid_level, color="k", ls="--", lw=1.2, label="PID (same episodes)")
    ax.set_xlabel("wall-clock time [min]")
    ax.set_ylabel("evaluation return")
    ax.legend(loc="best", fontsize=9)
    ax.grid(alpha=0.3)
    if path is None:
        return fig
    return _save(fig, path, dpi)
