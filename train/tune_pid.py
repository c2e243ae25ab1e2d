"""Tune the reference controller's gains by a grid search over seeds, per surface class.

    python -m train tune-pid            # print the ranking
    python -m train tune-pid --write    # and rewrite baselines/tuned.py with the winners

(``python -m train.tune_pid ...`` is the same command.)

Two gain sets are tuned (``ControllerConfig.floor_gains`` for floor and ceiling, ``wall_gains``
for inclined and vertical surfaces; the controller schedules them on the measured inclination).
Each candidate runs every scenario of its class for ``--seeds`` seeds with noise and the default
tether. Score, in order: success rate (higher), worst max cross-track error on scan segments in
steps of ``CT_QUANTUM`` (lower; finer differences are noise), mean max tracking error (lower:
closer to the paper's few-mm tracking). Re-run after changing the physical model.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from baselines import ControllerConfig, LoopGains, PIDPolicy
from baselines.tuned import TUNED
from train.argtypes import at_least, module_alias
from train.evaluate import make_env, rollout
from vortex_env.config import replace

#: scenario (with overrides) per surface class
CLASSES = {
    "floor": [("paper-sawtooth-ceiling", {}), ("paper-pulse-floor", {})],
    "wall": [("wall-sawtooth", {}), ("wall-sawtooth", {"inclination_deg": 45.0}),
             ("wall-sawtooth", {"inclination_deg": 135.0})],
}
#: resolution at which worst cross-track errors count as different [mm]
CT_QUANTUM = 0.5
#: the grid of each gain, per surface class (the rest of LoopGains stays at the start values)
GRID = {
    "floor": {"heading_kp": (2.0, 3.0, 4.0), "heading_kd": (0.05, 0.2), "lag_set": (0.02, 0.04),
              "los_lookahead": (0.05, 0.1)},
    "wall": {"heading_kp": (0.5, 1.0, 2.0), "heading_kd": (0.05, 0.2), "lag_set": (0.02, 0.05),
             "los_lookahead": (0.1, 0.2)},
}
#: start values: on walls line-of-sight guidance always (los_distance 0)
START = {"floor": LoopGains(los_distance=0.06), "wall": LoopGains(los_distance=0.0)}


def _run(args: tuple) -> tuple[bool, float, float]:
    """(success, max cross-track on scan [mm], max tracking error [mm]) of one episode."""
    cls, gains, scenario, overrides, seed = args
    cfg = replace(TUNED, **{f"{cls}_gains": gains})
    env = make_env(scenario, **overrides)
    metrics, _ = rollout(env, PIDPolicy(env, cfg), seed)
    env.close()
    ct = metrics["max_cross_track_scan_mm"]
    return metrics["success"], (ct if ct is not None else 1e9), metrics["max_tracking_error_mm"]


def score(cls: str, gains: LoopGains, seeds: int, pool: ProcessPoolExecutor
          ) -> tuple[float, float, float]:
    """(success rate, worst max cross-track [mm], mean max tracking error [mm]) of a candidate."""
    jobs = [(cls, gains, sc, ov, s) for sc, ov in CLASSES[cls] for s in range(seeds)]
    res = list(pool.map(_run, jobs))
    ok = np.mean([r[0] for r in res])
    worst = max(r[1] for r in res)
    return float(ok), float(worst), float(np.mean([r[2] for r in res]))


def candidates(cls: str) -> Iterator[LoopGains]:
    """Every gain set of the grid ``GRID[cls]`` (``"floor"`` or ``"wall"``), the other gains at
    ``START[cls]``."""
    grid = GRID[cls]
    for values in itertools.product(*grid.values()):
        yield replace(START[cls], **dict(zip(grid, values)))


def write_tuned(floor: LoopGains, wall: LoopGains, path: Path) -> None:
    """Rewrite ``baselines/tuned.py`` with the chosen gain sets.

    Every ``LoopGains`` field is written, and every switch of the shipped ``TUNED`` that differs
    from ``ControllerConfig()``'s default, so a rewrite changes the gains and nothing else. The
    file's docstring (where and how its values were chosen) is kept if it has one.
    """

    def fmt(g: LoopGains) -> str:
        args = ", ".join(f"{f.name}={getattr(g, f.name)!r}" for f in fields(LoopGains))
        return "LoopGains(" + args + ")"

    default = ControllerConfig()
    switches = [f"    {f.name}={getattr(TUNED, f.name)!r},\n" for f in fields(ControllerConfig)
                if f.name not in ("floor_gains", "wall_gains")
                and getattr(TUNED, f.name) != getattr(default, f.name)]
    docstring = ('"""The shipped controller gains, found by ``python -m train tune-pid``.\n\n'
                 'Re-tune after changing the model: ``python -m train tune-pid --write`` rewrites '
                 'this file.\n"""')
    if path.exists():
        old = path.read_text()
        if old.startswith('"""') and old.count('"""') >= 2:
            docstring = old[:old.index('"""', 3) + 3]
    text = (f"{docstring}\n\nfrom baselines.gains import ControllerConfig, LoopGains\n\n"
            "TUNED = ControllerConfig(\n" + "".join(switches)
            + f"    floor_gains={fmt(floor)},\n    wall_gains={fmt(wall)},\n)\n")
    path.write_text(text)


@dataclass
class TunePidArgs:
    """Arguments of ``python -m train tune-pid``."""

    seeds: int = 2  # seeds per scenario
    workers: int = field(default_factory=lambda: os.cpu_count() or 1)  # processes
    classes: tuple[str, ...] = tuple(CLASSES)  # surface classes to tune
    write: bool = False  # rewrite baselines/tuned.py with the winners


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``tune-pid`` (defaults: :class:`TunePidArgs`)."""
    d = TunePidArgs()
    p.add_argument("--seeds", type=at_least("--seeds", 1), default=d.seeds,
                   help="seeds per scenario")
    p.add_argument("--workers", type=int, default=d.workers, help="processes")
    p.add_argument("--classes", nargs="+", default=list(d.classes), choices=list(CLASSES),
                   help="surface classes to tune")
    p.add_argument("--write", action="store_true", help="rewrite baselines/tuned.py")


def args_from(a: argparse.Namespace) -> TunePidArgs:
    """:class:`TunePidArgs` from the parsed command line."""
    return TunePidArgs(seeds=a.seeds, workers=a.workers, classes=tuple(a.classes), write=a.write)


def tune_pid(args: TunePidArgs) -> dict[str, LoopGains]:
    """Rank every candidate of each class in ``args.classes``, print the ranking and return the
    best gain set per class (``floor``, ``wall``: the shipped one for a class not tuned); with
    ``args.write``, rewrite ``baselines/tuned.py`` with them."""
    best = {"floor": TUNED.floor_gains, "wall": TUNED.wall_gains}
    with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
        for cls in args.classes:
            ranked = []
            for g in candidates(cls):
                s = score(cls, g, args.seeds, pool)
                ranked.append((-s[0], math.ceil(s[1] / CT_QUANTUM), s[2], g))
                print(f"{cls:5s} kp={g.heading_kp:<4} kd={g.heading_kd:<5} lag={g.lag_set:<5} "
                      f"los={g.los_lookahead:<5} success={s[0]:.2f} worst_ct={s[1]:8.2f} mm "
                      f"tracking={s[2]:.1f} mm", flush=True)
            ranked.sort(key=lambda r: r[:3])
            best[cls] = ranked[0][3]
            print(f"best {cls}: {best[cls]}")
    if args.write:
        path = Path(__file__).resolve().parent.parent / "baselines" / "tuned.py"
        write_tuned(best["floor"], best["wall"], path)
        print(f"wrote {path}")
    return best


def main(argv: list[str] | None = None) -> int:
    """``python -m train.tune_pid ARGS``: the same command as ``python -m train tune-pid ARGS``."""
    return module_alias("train.tune_pid", __doc__.splitlines()[0], add_arguments,
                        lambda ns: tune_pid(args_from(ns)), argv)


if __name__ == "__main__":
    sys.exit(main())
