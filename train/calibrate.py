"""Identify the fidelity model's unknown parameters on the paper's Fig. 7 alone.

``python -m train calibrate`` runs the reference controller (``baselines.PIDPolicy``, the shipped
gains) on the ceiling sawtooth (``paper-sawtooth-ceiling``, Fig. 7) for every point of a grid of
the unknowns, scores each point by its distance to Fig. 7's figures, and prints the table and the
best point. Fig. 8 (the floor pulse) is not used: it is the prediction the fit is judged by
(``python -m train evaluate --policy pid --scenario paper-pulse-floor``).

The unknowns come in two groups that act on different figures, fitted one after the other (each
group's grid with the other group at its values so far):

* *force*: ``edf.tau`` (the fan's time constant) and ``sensors.imu_vibration`` (the EDF's
  vibration in the IMU: F_ref is computed from the measured tilt, and the paper names
  "measurement noise and induced vibrations" as the cause of its deviations) set the first
  throttle peak and the e_F band. The paper gives values here (the 70 % first peak, "about
  +-1 N"): :data:`TARGETS` turns each into the value fitted to and the scale of a unit miss, and
  the grid point of the least :func:`score` wins.
* *motion*: ``sensors.position_sigma`` (the motion capture's noise) sets the heading error and
  the tracking error's spread on the scan segments. For these the paper gives bounds, not values
  (the tracking error "stays under 4 mm", the heading "does not exceed +-0.1 rad"), which any
  small enough noise meets: a value fitted to a point inside a bound would be a guess. The
  identified noise is the *largest* on the grid with which every seed stays within
  :data:`BOUNDS`: the noisiest world the paper's figures allow, since a benchmark cleaner than
  the real robot flatters every controller.

The paper's tracking error is not a point target: the distance to p_ref is what the controller's
``lag_set`` keeps, less the latency's lag (``lag_set - v * mocap_latency``), so fitting the
latency to it would only fit the controller's choice. The latency keeps its assumed 20 ms (a
camera system's ~10 ms and a radio link's); the noise's spread on top of the lag is what the
bound limits.

The fit is made with the shipped controller: re-run it after changing the controller (its
heading error depends on the guidance law as much as on the noise). Every other parameter of the
model keeps its documented default.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from vortex_env.config import PhysicsConfig, replace

SCENARIO = "paper-sawtooth-ceiling"

#: Fig. 7's values as fit targets: metric -> (value fitted to, scale of a unit miss, the paper)
TARGETS: dict[str, tuple[float, float, str]] = {
    "p95_abs_force_error_N": (0.8, 0.2, "e_F at approximately +-1 N"),
    "first_peak_throttle": (0.70, 0.01, "an overshoot at around 70 % at the beginning"),
}
#: Fig. 7's bounds, met on every seed: metric -> (upper bound, the paper)
BOUNDS: dict[str, tuple[float, str]] = {
    "max_abs_heading_scan_rad": (0.1, "the heading does not exceed +-0.1 rad on the scan segments"),
    "max_tracking_error_scan_mm": (4.0, "the tracking error stays under 4 mm"),
}
#: metrics printed beside the fit, not scored
CHECKS = ("max_cross_track_scan_mm", "mean_adhesion_ref_N", "mean_throttle")
#: the force group is scored on these TARGETS; the motion group is judged by BOUNDS
GROUP_METRICS = {
    "force": ("p95_abs_force_error_N", "first_peak_throttle"),
}
#: the parameter the motion group takes at the largest value within BOUNDS
MOTION_PARAMETER = "sensors.position_sigma"
#: the grids: group -> {parameter "section.field": values}
GRIDS: dict[str, dict[str, tuple[float, ...]]] = {
    "force": {"edf.tau": (0.10, 0.125, 0.15, 0.175, 0.20),
              "sensors.imu_vibration": (0.0, 0.005, 0.01, 0.015, 0.02)},
    "motion": {"sensors.position_sigma": (0.0001, 0.00015, 0.0002, 0.00025, 0.0003, 0.00035,
                                          0.0004, 0.00045, 0.0005)},
}
#: the small grids of ``--quick`` (a smoke run of the method, not a fit)
QUICK_GRIDS: dict[str, dict[str, tuple[float, ...]]] = {
    "force": {"edf.tau": (0.10, 0.20), "sensors.imu_vibration": (0.01,)},
    "motion": {"sensors.position_sigma": (0.0001, 0.0003)},
}


@dataclass
class CalibrateArgs:
    """Arguments of ``python -m train calibrate``."""

    seeds: int = 5  # episodes per grid point (seeds 0 .. seeds-1: the paper table's five)
    quick: bool = False  # the small grids (a smoke run of the method)
    out: str | None = None  # folder for calibration.json; None: print only
    start: dict[str, float] = field(default_factory=dict)  # starting values by "section.field"


def with_values(physics: PhysicsConfig, values: dict[str, float]) -> PhysicsConfig:
    """``physics`` with ``{"section.field": value}`` set (``section`` a PhysicsConfig field)."""
    for key, value in values.items():
        section, _, name = key.partition(".")
        physics = replace(physics, **{section: replace(getattr(physics, section),
                                                       **{name: value})})
    return physics


def score(metrics: dict[str, float], keys: tuple[str, ...]) -> float:
    """Sum of squared misses of the mean metrics ``metrics`` on ``keys``, in units of
    :data:`TARGETS`' scales [-]."""
    return float(sum(((metrics[k] - TARGETS[k][0]) / TARGETS[k][1]) ** 2 for k in keys))


def _relation(metric: str) -> str:
    """The paper's words as a comparison: "under 4 mm" is strict, "does not exceed" is not."""
    return "<" if metric == "max_tracking_error_scan_mm" else "<="


def within_bounds(metrics: dict[str, float]) -> bool:
    """Whether every seed completed and its worst stays within :data:`BOUNDS`."""
    def ok(k: str, bound: float) -> bool:
        worst = metrics[f"worst_{k}"]
        return worst < bound if _relation(k) == "<" else worst <= bound

    return metrics["completed"] == 1.0 and all(ok(k, b) for k, (b, _) in BOUNDS.items())


def fig7_metrics(physics: PhysicsConfig, seeds: int) -> dict[str, float]:
    """Mean over ``seeds`` episodes of the PID on Fig. 7's scenario in world ``physics``, and
    the worst seed's value of each of :data:`BOUNDS` (``worst_<metric>``)."""
    from baselines import PIDPolicy
    from train.evaluate import make_env, rollout

    env = make_env(SCENARIO, physics=physics)
    policy = PIDPolicy(env)
    runs = [rollout(env, policy, seed)[0] for seed in range(seeds)]
    env.close()
    keys = (*TARGETS, *BOUNDS, *CHECKS)
    out = {k: float(np.mean([r[k] for r in runs])) for k in keys}
    out.update({f"worst_{k}": float(max(r[k] for r in runs)) for k in BOUNDS})
    out["completed"] = float(np.mean([r["success"] for r in runs]))
    return out


def fit_group(physics: PhysicsConfig, grid: dict[str, tuple[float, ...]],
              keys: tuple[str, ...], seeds: int, log: list[dict[str, Any]]
              ) -> dict[str, float]:
    """The grid point of the least :func:`score` on ``keys`` (an incomplete run never wins)."""
    best, best_score = None, math.inf
    names = list(grid)
    for point in itertools.product(*(grid[n] for n in names)):
        values = dict(zip(names, point))
        m = fig7_metrics(with_values(physics, values), seeds)
        s = score(m, keys) if m["completed"] == 1.0 else math.inf
        log.append({"values": values, "metrics": m, "score": s})
        print("  " + "  ".join(f"{n}={v:g}" for n, v in values.items())
              + "  " + "  ".join(f"{k}={m[k]:.3f}" for k in keys) + f"  score={s:.2f}",
              flush=True)
        if s < best_score:
            best, best_score = values, s
    if best is None:
        raise RuntimeError("no grid point completed every episode; widen the grid")
    return best


def fit_bounds(physics: PhysicsConfig, values: tuple[float, ...], seeds: int,
               log: list[dict[str, Any]]) -> dict[str, float]:
    """The largest of ``values`` of :data:`MOTION_PARAMETER` with which every seed stays within
    :data:`BOUNDS`."""
    best = None
    for value in sorted(values):
        m = fig7_metrics(with_values(physics, {MOTION_PARAMETER: value}), seeds)
        ok = within_bounds(m)
        log.append({"values": {MOTION_PARAMETER: value}, "metrics": m, "within_bounds": ok})
        print(f"  {MOTION_PARAMETER}={value:g}  "
              + "  ".join(f"worst {k}={m[f'worst_{k}']:.3f} ({_relation(k)} {b:g})"
                          for k, (b, _) in BOUNDS.items())
              + f"  {'within' if ok else 'outside'}", flush=True)
        if ok:
            best = value
    if best is None:
        raise RuntimeError(f"no {MOTION_PARAMETER} on the grid meets Fig. 7's bounds; "
                           "widen the grid")
    return {MOTION_PARAMETER: best}


def calibrate(args: CalibrateArgs) -> dict[str, Any]:
    """Fit the force group, then the motion group; print and return the fit."""
    grids = QUICK_GRIDS if args.quick else GRIDS
    physics = with_values(PhysicsConfig(), args.start)
    log: list[dict[str, Any]] = []
    chosen: dict[str, float] = dict(args.start)
    print(f"force group on {SCENARIO}, {args.seeds} seed(s) per point:", flush=True)
    best = fit_group(physics, grids["force"], GROUP_METRICS["force"], args.seeds, log)
    chosen.update(best)
    physics = with_values(physics, best)
    print(f"motion group: the largest {MOTION_PARAMETER} within Fig. 7's bounds on every seed:",
          flush=True)
    best = fit_bounds(physics, grids["motion"][MOTION_PARAMETER], args.seeds, log)
    chosen.update(best)
    physics = with_values(physics, best)
    final = fig7_metrics(physics, args.seeds)
    print("\nidentified on Fig. 7:")
    for k, v in chosen.items():
        print(f"  {k} = {v:g}")
    print("\nFig. 7 with them (mean over seeds) against the paper:")
    for k, (target, _, paper) in TARGETS.items():
        print(f"  {k}: {final[k]:.3f} (fitted to {target:g}; paper: {paper})")
    for k, (bound, paper) in BOUNDS.items():
        print(f"  {k}: worst {final[f'worst_{k}']:.3f}, mean {final[k]:.3f} (bound {bound:g}; "
              f"paper: {paper})")
    for k in (*CHECKS, "completed"):
        print(f"  {k}: {final[k]:.3f}")
    result = {"scenario": SCENARIO, "seeds": args.seeds, "targets": TARGETS, "bounds": BOUNDS,
              "identified": chosen, "fig7": final, "grid": log}
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "calibration.json").write_text(json.dumps(result, indent=1))
        print(f"wrote {out / 'calibration.json'}")
    return result
