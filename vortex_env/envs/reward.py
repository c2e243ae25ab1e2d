"""Named reward terms; the reward is their weighted sum (weights in ``RewardConfig``).

Each term is a unit-free number, positive for what we want and negative for what we don't. The
tracking term is positive (a robot near p_ref earns up to 1 per step), so while the robot tracks,
ending an episode early loses reward. It is not so far from p_ref: beyond ``tracking_scale``
(5 cm) the tracking term is 0 and a scan step costs up to ``heading + cross_track`` (0.8), so
a policy that falls 5-25 cm behind (the fast corner of ``wall-pulse``) earns less by going on
than by ending at ``lost_path`` (-``terminal``) once enough such steps lie ahead; a larger
``tracking_scale`` (e.g. 0.3 m, the ``lost_distance``) keeps going on worth it there.

============  ==========================================================  ================
term          per step                                                    range
============  ==========================================================  ================
tracking      ``1 - min(tracking_error / tracking_scale, 1)``             [0, 1]
heading       ``-|e_delta| / (pi/2)`` on scan segments, else 0            [-1, 0]
cross_track   ``-min(cross_track_error / cross_track_scale, 1)`` on scan   [-1, 0]
coverage      coverage gained this step (sums to the final coverage)      [0, 1]
progress      fraction of the trajectory p_ref advanced this step         [0, 1]
effort        ``-mean(action^2)``                                         [-1, 0]
smoothness    ``-mean((action - previous action)^2)``                     [-4, 0]
energy        ``-(EDF power / max power)``                                [-1, 0]
terminal      -1 on detached, off_surface, lost_path, tether_*, numerical  {-1, 0}
completion    +1 when the path is completed                               {0, 1}
============  ==========================================================  ================
"""

from __future__ import annotations

import math

import numpy as np

from vortex_env.config import RewardConfig

TERMS = ("tracking", "heading", "cross_track", "coverage", "progress", "effort", "smoothness",
         "energy", "terminal", "completion")

#: termination reasons that are failures
FAILURES = ("detached", "off_surface", "lost_path", "tether_overstretch", "tether_twist",
            "numerical")


def step_reward(tracking_error: float, heading_error: float, cross_track_error: float,
                scan: bool, coverage_gain: float,
                progress_gain: float, action: np.ndarray | list[float],
                prev_action: np.ndarray | list[float], throttle: float, exponent: float,
                termination_reason: str | None, cfg: RewardConfig
                ) -> tuple[float, dict[str, float]]:
    """``(weighted_sum(terms, cfg), terms)``: the named terms of one step (unweighted) and the
    reward, in one go (the env's per-step call: no lookup of the weights by name).

    Args:
        tracking_error: distance from the robot to p_ref [m] (NaN: the worst tracking term).
        heading_error: heading error e_delta towards p_ref [rad].
        cross_track_error: distance from the robot to the scan line, >= 0 [m].
        scan: whether p_ref is on a scan segment (the heading and cross-track terms apply).
        coverage_gain: fraction of the area covered this step [-].
        progress_gain: fraction of the trajectory p_ref advanced this step [-].
        action: this step's normalised action, entries in [-1, 1] [-].
        prev_action: the previous step's normalised action [-].
        throttle: the EDF throttle applied, in [0, 1] [-].
        exponent: the exponent of the EDF's electrical power in the throttle (the curve's
            exponent times ``edf.power_exponent``: ``EDF.power``); the energy term is
            ``-throttle**exponent``, the power over its maximum [-].
        termination_reason: why the episode ended this step, or ``None``.
        cfg: the reward's weights and scales.
    """
    a = action.tolist() if isinstance(action, np.ndarray) else action
    pa = prev_action.tolist() if isinstance(prev_action, np.ndarray) else prev_action
    n = len(a)
    # min(x, 1.0) written out below: the same result, NaN included, without the builtin
    # "not e <= 1": min(e, 1) that also maps a NaN (a numerical end) to the worst value
    e = tracking_error / cfg.tracking_scale
    tracking = 1.0 - (e if e <= 1.0 else 1.0)
    if scan:
        h = abs(heading_error) / (0.5 * math.pi)
        heading = -(h if h <= 1.0 else 1.0)
        e = cross_track_error / cfg.cross_track_scale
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
    energy = -(throttle**exponent)
    if termination_reason is None:
        terminal = completion = 0.0
    else:
        terminal = -1.0 if termination_reason in FAILURES else 0.0
        completion = 1.0 if termination_reason == "completed" else 0.0
    terms = {"tracking": tracking, "heading": heading, "cross_track": cross,
             "coverage": coverage_gain,
             "progress": progress_gain, "effort": effort, "smoothness": smoothness,
             "energy": energy, "terminal": terminal, "completion": completion}
    # = weighted_sum(terms, cfg): the same products, added left to right in the same order
    reward = (cfg.tracking * tracking + cfg.heading * heading + cfg.cross_track * cross
              + cfg.coverage * coverage_gain + cfg.progress * progress_gain
              + cfg.effort * effort + cfg.smoothness * smoothness + cfg.energy * energy
              + cfg.terminal * terminal + cfg.completion * completion)
    return reward, terms


def weighted_sum(terms: dict[str, float], cfg: RewardConfig) -> float:
    """The reward: the sum of each term times its weight."""
    return plain_sum([getattr(cfg, k) * v for k, v in terms.items()])


def plain_sum(values: list[float]) -> float:
    """``values`` added left to right, as ``sum`` does up to Python 3.11 (3.12's ``sum`` of
    floats is compensated and can differ in the last bit: episodes would differ by version)."""
    total = 0.0
    for v in values:
        total += v
    return total
