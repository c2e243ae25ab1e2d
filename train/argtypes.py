"""argparse helpers shared by the command lines: integer types whose errors name the flag and
the allowed range, a scenario preset type with a did-you-mean hint, and a help formatter that
shows the defaults."""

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
