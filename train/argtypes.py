"""argparse helpers shared by the command lines: integer types whose errors name the flag and
the allowed range, a scenario preset type with a did-you-mean hint, a help formatter that
shows the defaults, and the ``python -m train.<module>`` aliases of subcommands."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any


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


def positive_float(name: str, hi: float | None = None):
    """An argparse type: a finite number > 0 (and <= ``hi``), else an error naming the flag and
    the range."""
    import math

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not (math.isfinite(v) and v > 0 and (hi is None or v <= hi)):
            allowed = "> 0" if hi is None else f"(0, {hi:g}]"
            raise argparse.ArgumentTypeError(f"{name}={text} is out of range; allowed {allowed}")
        return v

    return parse


def scenario(text: str) -> str:
    """An argparse type: a scenario preset's name, else an error with the nearest one."""
    from vortex_env.scenarios import SCENARIOS

    if text not in SCENARIOS:
        import difflib

        near = difflib.get_close_matches(text, list(SCENARIOS), n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise argparse.ArgumentTypeError(f"unknown scenario {text!r}{hint} "
                                         f"Valid: {sorted(SCENARIOS)}")
    return text


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """Help that shows each option's default, unless it is empty (None, False, []) or the help
    text already says it."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        empty = default is None or default is False or default == [] or default is argparse.SUPPRESS
        if empty or "default" in text or not action.option_strings:
            return text
        return f"{text} (default: %(default)s)"


def module_alias(prog: str, description: str, add_arguments: Callable[[argparse.ArgumentParser],
                 None], run: Callable[[argparse.Namespace], Any],
                 argv: list[str] | None = None) -> int:
    """Run a subcommand as ``python -m <prog>``: the same options (``add_arguments``) and the same
    function (``run``, given the parsed namespace); ``argv`` defaults to ``sys.argv[1:]``."""
    p = argparse.ArgumentParser(prog=f"python -m {prog}", description=description,
                                formatter_class=DefaultsHelpFormatter)
    add_arguments(p)
    run(p.parse_args(argv))
    return 0
