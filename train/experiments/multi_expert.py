"""``imitate --expert-for PRESET=POLICY`` (repeatable): the episodes of that preset are labelled
by another expert than ``--expert``, so that one network is distilled from several policies,
each where it is best (``models/distilled_pid_ppo``: the PID on the paper presets, PPO on the
walls; docs/TRAINING.md)."""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from typing import Any

from train.argtypes import scenario


def expert_for_arg(text: str) -> tuple[str, str]:
    """The argparse type of ``--expert-for``: ``PRESET=POLICY`` -> ``(preset, policy)``."""
    preset, sep, policy = text.partition("=")
    if not sep or not policy:
        raise argparse.ArgumentTypeError(f"--expert-for {text!r}: expected PRESET=POLICY")
    return scenario(preset), policy


def add_expert_for_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--expert-for`` to ``imitate``'s parser (``dest="expert_for"``, a list of pairs)."""
    parser.add_argument("--expert-for", dest="expert_for", action="append", type=expert_for_arg,
                        default=[], metavar="PRESET=POLICY",
                        help="another expert on that preset (repeatable)")


def check_expert_for(expert_for: Mapping[str, str], scenarios: Sequence[str]) -> None:
    """A ``ValueError`` naming the flag unless each preset is one of ``scenarios`` and each
    policy names a policy (``train.policies.check_policy``)."""
    from train.policies import check_policy

    for s in expert_for:
        if s not in scenarios:
            raise ValueError(f"--expert-for {s}=...: {s!r} is not one of the --scenario "
                             f"presets {list(scenarios)}")
    for s, spec in expert_for.items():
        check_policy(spec, f"--expert-for {s}")


def experts_by_preset(expert_for: Mapping[str, str], env: Any) -> dict[str, Any]:
    """The policy of each ``--expert-for`` preset, made for ``env``."""
    from train.policies import make_policy_factory

    return {s: make_policy_factory(spec)[1](env) for s, spec in expert_for.items()}
