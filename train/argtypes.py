"""argparse types shared by the command lines: errors name the flag and the allowed range."""

from __future__ import annotations

import argparse


def at_least(name: str, lo: int, hi: int | None = None):
    """An argparse type: an integer >= ``lo`` (and <= ``hi``), else an error naming the flag and
    the range."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if v < lo or (hi is not None and v > hi):
            allowed = f">= {lo}" if hi is None else f"[{lo}, {hi}]"
            raise argparse.ArgumentTypeError(f"{name}={v} is out of range; allowed {allowed}")
        return v

    return parse
