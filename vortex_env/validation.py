"""Validation helpers of the configs: range, integer and choice checks that name the field,
``from_dict`` (plain data to nested frozen dataclasses, rejecting unknown keys with a suggestion),
``load_file`` (YAML/JSON) and ``replace``.

This module imports neither gymnasium nor pymunk.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import numbers
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")


def check_range(
    name: str,
    value: float,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
) -> float:
    """Return ``value`` as float if it lies in the interval, else raise ``ValueError`` naming it.

    Only real numbers pass (int, float, numpy scalars): a string such as ``"0.5"`` or a bool is an
    error here rather than a ``TypeError`` deep in the physics later.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    v = float(value)
    bad = (
        not math.isfinite(v)
        or (v <= lo if lo_open else v < lo)
        or (v >= hi if hi_open else v > hi)
    )
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        raise ValueError(f"{name}={value!r} is out of range; allowed {left}{lo}, {hi}{right}")
    return v


def check_int(name: str, value: Any, lo: int, hi: int) -> int:
    """Return ``value`` if it is an integer in ``[lo, hi]``, else raise ``ValueError`` naming it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if not lo <= value <= hi:
        raise ValueError(f"{name}={value!r} is out of range; allowed integers [{lo}, {hi}]")
    return int(value)


def check_choice(name: str, value: Any, choices: tuple) -> Any:
    """Raise ``ValueError`` naming ``name`` unless ``value`` is one of ``choices``."""
    if value not in choices:
        raise ValueError(f"{name}={value!r} is not allowed; choose one of {list(choices)}")
    return value


def unknown_key_error(kind: str, key: str, valid: list[str]) -> ValueError:
    """The error for an unknown key, with the nearest valid name suggested."""
    near = difflib.get_close_matches(key, valid, n=1)
    hint = f"; did you mean {near[0]!r}?" if near else "."
    return ValueError(f"unknown {kind} {key!r}{hint} Valid: {sorted(valid)}")


def from_dict(cls: type[T], data: Mapping[str, Any] | None, *, kind: str | None = None) -> T:
    """Build dataclass ``cls`` from ``data``; nested dataclass fields accept nested mappings."""
    data = dict(data or {})
    names = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    kind = kind or f"{cls.__name__} field"
    kwargs = {}
    for key, value in data.items():
        if key not in names:
            raise unknown_key_error(kind, key, list(names))
        default = names[key].default_factory  # type: ignore[misc]
        if isinstance(value, Mapping) and default is not dataclasses.MISSING:
            sub = default()
            if dataclasses.is_dataclass(sub):
                value = from_dict(type(sub), value, kind=f"{key} field")
        kwargs[key] = value
    return cls(**kwargs)


def load_file(path: str | Path) -> dict[str, Any]:
    """Plain data from a ``.yaml``/``.yml`` or ``.json`` file (YAML read with ``safe_load``)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"config file {str(path)!r} does not exist")
    text = path.read_text()
    if path.suffix in (".yaml", ".yml"):
        import yaml

        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:  # a !!python tag, bad syntax: not plain values
            raise ValueError(f"config file {str(path)!r}: not plain YAML values: {exc}") from exc
    elif path.suffix == ".json":
        data = json.loads(text)
    else:
        raise ValueError(f"config file {str(path)!r}: suffix {path.suffix!r} is not one of "
                         "['.yaml', '.yml', '.json']")
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ValueError(f"config file {str(path)!r} must hold a mapping, not "
                         f"{type(data).__name__}")
    return dict(data)


def replace(obj: T, **changes: Any) -> T:
    """``dataclasses.replace`` that rejects unknown names with a suggestion."""
    valid = [f.name for f in dataclasses.fields(obj)]  # type: ignore[arg-type]
    for key in changes:
        if key not in valid:
            raise unknown_key_error(f"{type(obj).__name__} field", key, valid)
    return dataclasses.replace(obj, **changes)  # type: ignore[type-var]
