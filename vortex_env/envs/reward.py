"""Named reward terms; the reward is their weighted sum (weights in ``RewardConfig``).

Each term is a unit-free number, positive for what we want and negative for what we don't. The
tracking term is positive (a robot near p_ref earns up to 1 per step), so while the robot tracks,
ending an episode early loses reward. It is not so far from p_ref: beyond ``tracking_scale``
(5 cm) the tracking term is 0 and a scan step costs up to ``heading + cross_track`` (0.8), so
a policy that falls 5-25 cm behind (the fast corner of ``wall-pulse``) earns less by going on
than by ending at ``lost_path`` (-``terminal``) once enough such steps lie ahead; a larger
``tracking_scale`` (e.g. 0.3 m, the ``lost_distance``) keeps going on worth it there. At the
path's end p_ref stops, and a robot within ``tracking_scale`` of it but outside
``task.finish_radius`` (3 cm) keeps earning the tracking term every step until the time limit,
where arriving pays ``completion`` once: with the default 5 cm this is a 2 cm band, with a
widened scale it pays for stopping short of the end (a policy trained at 0.25 m stood 7-8 cm
short: docs/WALL_PULSE.md).

The terms, their formulas, ranges and default weights are the table of the env's docstring
(:class:`~vortex_env.envs.climb_env.VortexClimbEnv`, "Rewards"). :data:`TERMS` is their one list:
it orders ``info["rewards"]`` and the weighted sum, and each name is a weight of ``RewardConfig``
(``tests/envs/test_reward_terms.py`` checks the three agree).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from vortex_env.config import RewardConfig

if TYPE_CHECKING:  # type hints only
    from vortex_env.envs.step_state import StepState

#: the reward's named terms, in the order of ``info["rewards"]`` and of the weighted sum
TERMS = ("tracking", "heading", "cross_track", "coverage", "progress", "effort", "smoothness",
         "energy", "terminal", "completion", "alignment")

#: termination reasons that are failures
FAILURES = ("detached", "off_surface", "lost_path", "tether_overstretch", "tether_twist",
            "numerical")


def reward_weights(cfg: RewardConfig) -> tuple[float, ...]:
    """The weights of ``cfg`` in the order of :data:`TERMS`."""
    return tuple(getattr(cfg, name) for name in TERMS)


def step_reward(step: StepState, cfg: RewardConfig, power_exponent: float,
                weights: tuple[float, ...] | None = None) -> tuple[float, dict[str, float]]:
    """``(weighted_sum(terms, cfg), terms)``: the named terms of one step (unweighted, in the
    order of :data:`TERMS`) and the reward.

    From ``step`` (a :class:`~vortex_env.envs.step_state.StepState`): the tracking error [m],
    the heading error [rad], the cross-track error [m] (NaN errors give the worst terms),
    whether p_ref is on a scan (the heading and cross-track terms apply only there), the
    coverage and progress gained [-], the action and the previous one [-], the throttle [0-1]
    and the termination reason. ``power_exponent``: the EDF's electrical power goes as
    ``throttle**power_exponent`` (the curve's exponent times ``edf.power_exponent``:
    ``EDF.power``), so the energy term, the power over its maximum, is
    ``-throttle**power_exponent``. ``weights``: :func:`reward_weights` of ``cfg``, when the
    caller has them (the env, once per episode).
    """
    a, pa = step.action, step.prev_action
    n = len(a)
    # min(x, 1.0) written out below: the same result, NaN included, without the builtin
    # "not e <= 1": min(e, 1) that also maps a NaN (a numerical end) to the worst value
    e = step.tracking_error / cfg.tracking_scale
    tracking = 1.0 - (e if e <= 1.0 else 1.0)
    if step.scan:
        h = abs(step.heading_error) / (0.5 * math.pi)
        heading = -(h if h <= 1.0 else 1.0)
        e = step.cross_track_error / cfg.cross_track_scale
        cross = -(e if e <= 1.0 else 1.0)
    else:
        heading = cross = 0.0
    if n == 2:  # the sums of lists as below, without building them in comprehensions
        a0, a1 = a
        d0, d1 = a0 - pa[0], a1 - pa[1]
        effort = -(a0 * a0 + a1 * a1) / n
        smoothness = -(d0**2 + d1**2) / n
    else:
        effort = -plain_sum([x * x for x in a]) / n
        smoothness = -plain_sum([(x - y) ** 2 for x, y in zip(a, pa)]) / n
    energy = -(step.throttle**power_exponent)
    reason = step.reason
    if reason is None:
        terminal = completion = 0.0
    else:
        terminal = -1.0 if reason in FAILURES else 0.0
        completion = 1.0 if reason == "completed" else 0.0
    coverage, progress = step.coverage_gain, step.progress_gain
    alignment = -step.alignment_error / (0.5 * math.pi)
    # = dict(zip(TERMS, values)) and weighted_sum(terms, cfg), written out (a third of the
    # cost; tests/envs/test_reward_terms.py checks the keys, tests/test_fast_paths.py the sum)
    terms = {"tracking": tracking, "heading": heading, "cross_track": cross,
             "coverage": coverage, "progress": progress, "effort": effort,
             "smoothness": smoothness, "energy": energy, "terminal": terminal,
             "completion": completion, "alignment": alignment}
    w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10 = (weights if weights is not None
                                              else reward_weights(cfg))  # in TERMS' order
    reward = (w0 * tracking + w1 * heading + w2 * cross + w3 * coverage + w4 * progress
              + w5 * effort + w6 * smoothness + w7 * energy + w8 * terminal + w9 * completion
              + w10 * alignment)
    return reward, terms


def weighted_sum(terms: dict[str, float], cfg: RewardConfig) -> float:
    """The reward: the sum of each term times its weight, in the order of :data:`TERMS`."""
    return dot(reward_weights(cfg), [terms[name] for name in TERMS])


def dot(weights: tuple[float, ...], values: tuple[float, ...] | list[float]) -> float:
    """``sum(w * v)`` added left to right from the first product (as the plain expression
    ``w0 * v0 + w1 * v1 + ...`` does; not from 0.0, which would turn a -0.0 into 0.0)."""
    pairs = zip(weights, values)
    w, v = next(pairs)
    total = w * v
    for w, v in pairs:
        total += w * v
    return total


def plain_sum(values: list[float]) -> float:
    """``values`` added left to right, as ``sum`` does up to Python 3.11 (3.12's ``sum`` of
    floats is compensated and can differ in the last bit: episodes would differ by version)."""
    total = 0.0
    for v in values:
        total += v
    return total
