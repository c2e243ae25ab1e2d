"""The paper's question on a curved surface: sawtooth against pulse on a fuselage (and a pipe).

    python benchmarks/curved_compare.py [--episodes 5] [--seed 0] [--policies pid pursuit ...]
                                        [--out runs/curved] [--no-flat-twins] [--env KEY=VALUE]

Runs every policy on ``fuselage-sawtooth``, ``fuselage-pulse`` and ``pipe-sawtooth`` and, unless
``--no-flat-twins``, on each one's *flat twin*: the same scenario on a flat panel inclined as the
scan area's centre (``surface="flat"``, ``inclination_deg`` = the area's local inclination), so
that what the curvature does (the chassis warp, the skirt's adhesion loss, the inclination
varying across the area) is told apart from what the inclination alone does. Prints a markdown
table (mean over seeds; success as completed/episodes) and writes the records to
``OUT/results.json`` (the ``evaluate`` records, plus ``"surface"``). Episode k uses seed
``seed + k``, as ``python -m train evaluate`` does; the policies act deterministically.
``--env KEY=VALUE`` passes a ``gymnasium.make`` keyword to every env, as ``train evaluate
--env`` does (e.g. ``--env 'physics={"curvature": {"wheel_stiffness": 5000}}'``).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # `python benchmarks/curved_compare.py` from a checkout
    sys.path.insert(0, str(ROOT))

from train.__main__ import _env_kwarg  # noqa: E402  (KEY=VALUE, as train evaluate --env)
from train.evaluate import evaluate, write_results  # noqa: E402
from train.policies import make_policy_factory, trained_env_kwargs  # noqa: E402
from vortex_env.scenarios import SCENARIOS  # noqa: E402

CURVED = ("fuselage-sawtooth", "fuselage-pulse", "pipe-sawtooth")
#: the policies of the table: the PID, pursuit and the shipped learned ones
POLICIES = ("pid", "pursuit", "models/residual_default.zip", "models/ppo_staged_ideal.zip",
            "models/distilled_pid_ppo.zip", "models/ppo_from_distilled.zip",
            "models/imitation_wall_pulse.zip")
#: table columns: (header, metric, format, scale)
COLUMNS = (
    ("RMS ct scan [mm]", "rms_cross_track_scan_mm", "{:.2f}", 1.0),
    ("max ct scan [mm]", "max_cross_track_scan_mm", "{:.2f}", 1.0),
    ("max tracking [mm]", "max_tracking_error_mm", "{:.0f}", 1.0),
    ("3 wheels [%]", "three_wheel_fraction", "{:.1f}", 100.0),
    ("any lifted [%]", "wheel_lift_fraction", "{:.1f}", 100.0),
    ("wheels sliding [%]", "sliding_wheel_fraction", "{:.2f}", 100.0),
    ("mean throttle", "mean_throttle", "{:.2f}", 1.0),
    ("energy [kJ]", "energy_J", "{:.1f}", 1e-3),
    ("time [s]", "episode_time_s", "{:.0f}", 1.0),
)


def flat_twin(name: str) -> dict:
    """The env kwargs of ``name``'s flat twin: a flat panel at the area centre's inclination."""
    return {"surface": "flat", "inclination_deg": round(math.degrees(SCENARIOS[name].alpha), 9)}


def table(records: list[dict]) -> str:
    """Markdown: one row per (scenario, surface, policy) in the order run."""
    groups: dict[tuple[str, str, str], list[dict]] = {}
    for r in records:
        groups.setdefault((r["scenario"], r["surface"], r["policy"]), []).append(r)
    head = ["scenario", "surface", "policy", "success"] + [c[0] for c in COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (sc, surface, pol), recs in groups.items():
        done = sum(bool(r["metrics"]["success"]) for r in recs)
        cells = [sc, surface, pol, f"{done}/{len(recs)}"]
        for _, key, fmt, scale in COLUMNS:
            vals = [r["metrics"].get(key) for r in recs]
            vals = [float(v) * scale for v in vals if v is not None]
            cells.append(fmt.format(float(np.mean(vals))) if vals else "—")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=5, help="seeds per scenario")
    ap.add_argument("--seed", type=int, default=0, help="first seed; episode k uses seed + k")
    ap.add_argument("--policies", nargs="+", default=list(POLICIES),
                    help="policy names (pid, pursuit, ...) or model files")
    ap.add_argument("--scenarios", nargs="+", default=list(CURVED), choices=sorted(SCENARIOS))
    ap.add_argument("--no-flat-twins", action="store_true", help="the curved presets only")
    ap.add_argument("--out", default="runs/curved", help="folder for results.json")
    ap.add_argument("--env", action="append", type=_env_kwarg, default=[], metavar="KEY=VALUE",
                    help="gymnasium.make kwarg for every env (VALUE parsed as JSON)")
    a = ap.parse_args(argv)
    if a.episodes < 1:
        ap.error("--episodes must be >= 1")
    records = []
    for spec in a.policies:
        name, factory = make_policy_factory(spec)
        for sc in a.scenarios:
            variants = [("cylinder" if SCENARIOS[sc].surface == "cylinder" else "flat", {})]
            if not a.no_flat_twins and SCENARIOS[sc].surface == "cylinder":
                twin = flat_twin(sc)
                variants.append((f"flat {twin['inclination_deg']:g}°", twin))
            for surface, extra in variants:
                t0 = time.time()
                recs, _ = evaluate(name, factory, sc, a.episodes, a.seed,
                                   {**trained_env_kwargs(spec), **dict(a.env), **extra})
                for r in recs:
                    r["surface"] = surface
                records += recs
                print(f"{name} on {sc} ({surface}): {a.episodes} episodes in "
                      f"{time.time() - t0:.1f} s", file=sys.stderr)
    path = write_results(records, a.out)
    print(table(records))
    print(f"\nwrote {path}", file=sys.stderr)
    return records


if __name__ == "__main__":
    main()
