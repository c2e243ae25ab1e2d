"""Tables: the paper's figures beside the simulated ones, and policy comparisons."""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

Check = Callable[[float], bool]


def _lt(x: float) -> Check:
    return lambda v: v < x


def _le(x: float) -> Check:
    return lambda v: v <= x


def _within(c: float, tol: float) -> Check:
    return lambda v: abs(v - c) <= tol


#: per paper scenario: (row label, metric, paper's value, requirement text, check on every
#: seed, None: shown, not judged). The paper's tracking error is judged on the scan segments
#: (``max_tracking_error_scan_mm``, the distance to p_ref there); the maximum over the whole
#: episode is shown beside it (on the pulse p_ref runs on while the robot turns in place at the
#: corners, so it is large there by design).
PAPER_ROWS: dict[str, list[tuple[str, str, str, str, Check | None]]] = {
    "paper-sawtooth-ceiling": [
        ("max tracking error on scan [mm]", "max_tracking_error_scan_mm", "< 4", "< 4",
         _lt(4.0)),
        ("max tracking error, whole run [mm]", "max_tracking_error_mm", "—", "—", None),
        ("max cross-track on scan [mm]", "max_cross_track_scan_mm", "—", "—", None),
        ("max |heading error| on scan [rad]", "max_abs_heading_scan_rad", "±0.1", "<= 0.1",
         _le(0.1)),
        ("mean F_ref [N]", "mean_adhesion_ref_N", "≈ 36", "36 ± 2", _within(36.0, 2.0)),
        ("|e_F| 95th pct after 5 s [N]", "p95_abs_force_error_N", "≈ ±1", "<= 1.2", _le(1.2)),
        ("mean throttle [-]", "mean_throttle", "≈ 0.64", "0.64 ± 0.04", _within(0.64, 0.04)),
        ("first throttle peak [-]", "first_peak_throttle", "≈ 0.70", "0.70 ± 0.03",
         _within(0.70, 0.03)),
        ("completed [-]", "success", "yes", "all", lambda v: v >= 1.0),
    ],
    "paper-pulse-floor": [
        ("max tracking error on scan [mm]", "max_tracking_error_scan_mm", "6", "<= 6",
         _le(6.0)),
        ("max tracking error, whole run [mm]", "max_tracking_error_mm", "—", "—", None),
        ("max cross-track on scan [mm]", "max_cross_track_scan_mm", "—", "—", None),
        ("mean speed on scan [m/s]", "mean_speed_scan_mps", "0.06", "0.06 ± 0.005",
         _within(0.06, 0.005)),
        ("max |heading error| on scan [rad]", "max_abs_heading_scan_rad", "≈ 0 off turns",
         "<= 0.1", _le(0.1)),
        ("completed [-]", "success", "yes", "all", lambda v: v >= 1.0),
    ],
}

#: rows the shipped PID is known not to meet, and why (docs/REPRODUCTION.md): their verdict
#: reads "NO (known)", so that a new failure stands out from the documented ones. The ideal
#: world (``fidelity="ideal"``) starts with the fan spun up: no start-up overshoot there.
KNOWN_DEVIATIONS: dict[str, str] = {
    "first_peak_throttle": "with fidelity='ideal' episodes start with the fan at its steady "
                           "state: no start-up overshoot",
}

#: comparison columns: (header, metric, format)
COMPARE_COLUMNS = [
    ("success", "success", "{:.2f}"),
    ("ct_max_mm", "max_cross_track_scan_mm", "{:.2f}"),
    ("ct_rms_mm", "rms_cross_track_scan_mm", "{:.2f}"),
    ("head_max_rad", "max_abs_heading_scan_rad", "{:.3f}"),
    ("time_s", "episode_time_s", "{:.1f}"),  # to the end, completed or not
    ("done_s", "completion_time_s", "{:.1f}"),  # completion time, over the completed episodes
    ("coverage", "coverage", "{:.3f}"),
    ("energy_J", "energy_J", "{:.0f}"),
]


def _values(records: Sequence[dict], key: str) -> np.ndarray:
    vals = [r["metrics"].get(key) for r in records]
    return np.array([float(v) if v is not None else math.nan for v in vals])


def worst(key: str, vals: np.ndarray) -> float:
    """The worst value over seeds: the min of the success rate, else the max (the rows of a
    mean value show the seed farthest from the mean instead: ``paper_table``)."""
    if key == "success":
        return float(np.nanmin(vals))
    return float(np.nanmax(vals))


def paper_table(scenario: str, records: Sequence[dict], policy: str = "") -> tuple[str, bool]:
    """Markdown table of the paper's figures beside the simulated mean and worst; all ok?
    A row of :data:`KNOWN_DEVIATIONS` that fails reads "NO (known)" (and still counts)."""
    rows = PAPER_ROWS.get(scenario)
    if not rows:
        return "", True
    lines = [f"### {scenario}{' — ' + policy if policy else ''} ({len(records)} seeds)", "",
             "| figure | paper | required | sim mean | sim worst | ok |",
             "|---|---|---|---|---|---|"]
    all_ok = True
    for label, key, paper, req, check in rows:
        vals = _values(records, key)
        mean = float(np.nanmean(vals)) if np.isfinite(vals).any() else math.nan
        if key in ("mean_speed_scan_mps", "mean_throttle", "mean_adhesion_ref_N",
                   "first_peak_throttle") and check:
            # the seed farthest from the mean over seeds
            w = float(vals[np.nanargmax(np.abs(vals - np.nanmean(vals)))])
        else:
            w = worst(key, vals)
        ok = bool(all(check(v) for v in vals)) if check else True
        worst_txt = f"{w:.3f}"
        all_ok &= ok
        verdict = "—" if check is None else "yes" if ok else (
            "NO (known)" if key in KNOWN_DEVIATIONS else "NO")
        lines.append(f"| {label} | {paper} | {req} | {mean:.3f} | {worst_txt} | {verdict} |")
    return "\n".join(lines), all_ok


def compare_table(records: Sequence[dict]) -> str:
    """Markdown table: one row per (policy, scenario), mean over seeds of each column."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in records:
        groups.setdefault((r["policy"], r["scenario"]), []).append(r)
    head = "| policy | scenario | n | " + " | ".join(c[0] for c in COMPARE_COLUMNS) + " |"
    lines = [head, "|" + "---|" * (3 + len(COMPARE_COLUMNS))]
    for (pol, sc), recs in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        cells = []
        for _, key, fmt in COMPARE_COLUMNS:
            vals = _values(recs, key)
            cells.append(fmt.format(float(np.nanmean(vals))) if np.isfinite(vals).any() else "—")
        lines.append(f"| {pol} | {sc} | {len(recs)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_csv(records: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """One row per record: policy, scenario, seed, then every metric."""
    path = Path(path)
    keys: list[str] = []
    for r in records:
        for k in r["metrics"]:
            if k not in keys:
                keys.append(k)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "scenario", "seed", *keys])
        for r in records:
            metrics = (r["metrics"].get(k) for k in keys)
            w.writerow([r["policy"], r["scenario"], r["seed"], *metrics])
    return path
