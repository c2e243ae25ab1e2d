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

Ray is optional (``pip install -c constraints.txt -e ".[sweep]"``) and imported only inside the
functions that run.
"""

from __future__ import annotations

import argparse
import sys

from train.sweep.grid import (  # noqa: F401  (the package's public names)
    AXES,
    BUILTIN_POLICIES,
    CELL_FORMAT,
    GRID_DIR,
    INSTALL_HINT,
    LEARNED_ALGOS,
    LEARNED_MODES,
    SUMMARY_METRICS,
    RayMissing,
    import_ray,
    load_grid,
    metric_names,
    resolve_grid_path,
    validate_grid,
)
from train.sweep.keys import (  # noqa: F401  (the package's public names)
    canonical,
    config_hash,
    model_digest,
    model_files,
)
from train.sweep.plan import Cell, Plan, Trial, cell_path, expand, read_cell, write_cell  # noqa: F401
from train.sweep.report import (  # noqa: F401
    group_records,
    merge,
    plot_metric,
    stats,
    summary_table,
    t95,
    write_csv,
    write_outputs,
)
from train.sweep.run import init_ray, run_sweep, train_trial  # noqa: F401


def _positive_int(text: str) -> int:
    """``--num-cpus``: an integer >= 1, else an error naming the flag (before Ray starts)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--num-cpus must be an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"--num-cpus={v} is out of range; allowed >= 1")
    return v


# ====================================================================== command line

def add_arguments(p: argparse.ArgumentParser) -> None:
    """The ``python -m train sweep`` options."""
    p.add_argument("--grid", required=True, metavar="FILE",
                   help="YAML grid, or a shipped one's name (tiny, paper_comparison)")
    p.add_argument("--out", help="output folder (default: the grid's 'out', else "
                                 "runs/sweeps/<name>)")
    p.add_argument("--address", help="Ray cluster to join, e.g. HEAD:6379 or auto "
                                     "(default: $RAY_ADDRESS, else a local instance)")
    p.add_argument("--num-cpus", type=_positive_int, default=None,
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
    if res.get("interrupted"):
        return 130  # the shell's code for SIGINT
    return 1 if res["failed"] else 0
