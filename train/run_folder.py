"""The files of a run folder and of a saved model, written atomically where a reader may look.

A run folder (``python -m train train``, ``python -m train imitate``) holds ``config.json``
(resolved arguments and hyperparameters), ``command.txt`` (the run's command line, then one line
per ``--resume`` session), ``monitor/session<k>/`` (episode logs), ``checkpoints/last.*``, and
the saved models. A saved model is ``<stem>.zip`` with ``<stem>.vecnormalize.pkl`` (observation
statistics, when the run normalises) and ``<stem>.json`` (its record: ``algo``, ``residual``,
``env_kwargs``, ...; ``train.policies.load_model`` reads it) beside it.

Imports neither stable-baselines3 nor another ``train`` module: the training code, the callbacks
and the imitation all write through this module.
"""

from __future__ import annotations

import json
import os
import platform
import shlex
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

#: the stem of a run's checkpoint in ``checkpoints/``
CHECKPOINT_NAME = "last"
#: the stem of the best model of the periodic evaluation (SB3 ``EvalCallback``'s file name)
BEST_NAME = "best_model"


def sidecars(model_path: Path) -> tuple[Path, Path]:
    """The VecNormalize statistics and record files that belong to a model file."""
    stem = model_path.with_suffix("")
    return Path(f"{stem}.vecnormalize.pkl"), Path(f"{stem}.json")


def atomic_save(save: Callable[[Path], Any], path: Path) -> None:
    """Call ``save(tmp)`` then rename onto ``path``: a reader never sees a half-written file."""
    tmp = path.with_name(f".{path.name}.tmp")
    save(tmp)
    os.replace(tmp, path)


def save_model_files(stem: Path, model: Any, venv: Any, record: dict[str, Any]) -> None:
    """Atomically write a loadable model: ``<stem>.zip`` (unless ``model`` is None: SB3's
    ``EvalCallback`` wrote it), ``<stem>.vecnormalize.pkl`` (when ``venv`` normalises) and
    ``<stem>.json``, its record."""
    if model is not None:
        atomic_save(lambda p: model.save(str(p)), stem.with_name(stem.name + ".zip"))
    if hasattr(venv, "obs_rms"):
        atomic_save(lambda p: venv.save(str(p)), stem.with_name(stem.name + ".vecnormalize.pkl"))
    atomic_save(lambda p: p.write_text(json.dumps(record, indent=1)),
                stem.with_name(stem.name + ".json"))


def save_checkpoint(model: Any, run: Path, record: dict[str, Any]) -> None:
    """``checkpoints/last.*`` (:func:`save_model_files`) with the model's record, so that the
    checkpoint loads as what it is, e.g. a residual policy."""
    (run / "checkpoints").mkdir(parents=True, exist_ok=True)
    save_model_files(run / "checkpoints" / CHECKPOINT_NAME, model, model.get_env(), record)


def command_line(argv: Sequence[str] | None = None) -> str:
    """The shell-quoted ``python -m train ...`` line of ``argv`` (default ``sys.argv[1:]``)."""
    return " ".join(shlex.quote(a) for a in ["python", "-m", "train", *(argv or sys.argv[1:])])


def write_commands(run: Path, cmd: str, *, resumed: bool = False) -> list[str]:
    """Write ``command.txt``: ``cmd`` alone, or (``resumed``) after the lines already there.
    Returns the lines written: the run's own command first, then one per resumed session."""
    path = run / "command.txt"
    earlier = path.read_text().splitlines() if resumed and path.is_file() else []
    commands = [*earlier, cmd]
    path.write_text("\n".join(commands) + "\n")
    return commands


def write_config(run: Path, config: dict[str, Any]) -> None:
    """Write ``config.json`` (the resolved arguments and hyperparameters)."""
    (run / "config.json").write_text(json.dumps(config, indent=1))


def read_config(run: Path) -> dict[str, Any]:
    """A run folder's ``config.json``; a ``ValueError`` if ``run`` has none."""
    path = run / "config.json"
    if not path.is_file():
        raise ValueError(f"--resume {str(run)!r}: not a run folder (no config.json)")
    return json.loads(path.read_text())


def new_monitor_dir(run: Path) -> Path:
    """``monitor/session<k>`` for the next session (the folder is not made): a resumed run keeps
    the earlier sessions' episode logs."""
    (run / "monitor").mkdir(exist_ok=True)
    session = len([p for p in (run / "monitor").iterdir() if p.is_dir()])
    return run / "monitor" / f"session{session}"


def versions() -> dict[str, Any]:
    """Package versions and a hardware summary."""
    import gymnasium
    import pymunk
    import stable_baselines3
    import torch

    return {"python": sys.version.split()[0], "numpy": np.__version__,
            "gymnasium": gymnasium.__version__, "pymunk": pymunk.version,
            "stable_baselines3": stable_baselines3.__version__, "torch": torch.__version__,
            "project_commit": _project_commit(),
            "platform": platform.platform(), "processor": _processor(),
            "cpus": os.cpu_count(), "torch_threads": torch.get_num_threads()}


def _processor() -> str:
    """The CPU's model name (``platform.processor()`` is empty on many Linux systems)."""
    name = platform.processor()
    cpuinfo = Path("/proc/cpuinfo")
    if not name and cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return name


def _project_commit() -> str | None:
    """The git commit of this checkout (``+dirty`` with uncommitted changes), None outside git."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("+dirty" if dirty else "")
