"""What identifies a sweep cell or trial: canonical JSON, its hash, a model's content digest;
and two small formatting helpers of the records."""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np


def canonical(x: Any) -> Any:
    """A JSON-ready copy with tuples as lists and integral floats as ints (so 135 == 135.0)."""
    if isinstance(x, Mapping):
        return {str(k): canonical(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [canonical(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return int(x) if x.is_integer() and abs(x) < 2**53 else x
    if x is None or isinstance(x, str):
        return x
    raise TypeError(f"cannot hash a {type(x).__name__} ({x!r}) in a sweep config")


def config_hash(config: Mapping[str, Any], n: int = 16) -> str:
    """Stable hex digest of a config: key order, tuples vs lists, 1 vs 1.0 do not matter."""
    text = json.dumps(canonical(config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:n]


def model_files(path: str | Path) -> list[Path]:
    """A model file and those of its sidecars that exist (all of them define the policy)."""
    from train.run_folder import sidecars

    path = Path(path)
    return [path, *(p for p in sidecars(path) if p.is_file())]


def model_digest(path: str | Path) -> str:
    """sha256 over the contents of a model file and its sidecars."""
    h = hashlib.sha256()
    for p in model_files(path):
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


def as_float(v: Any) -> float:
    """A metric as a float: None (not measured) is NaN."""
    return math.nan if v is None else float(v)


def kw_text(kw: Mapping) -> str:
    """``k=v, ...`` of a cell's env kwargs, sorted by name (for logs and tables)."""
    return ", ".join(f"{k}={v}" for k, v in sorted(kw.items()))
