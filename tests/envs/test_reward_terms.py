"""The reward's terms have one list: ``reward.TERMS``. The env docstring's reward table, the
weights of ``RewardConfig`` and ``info["rewards"]`` must name the same terms, in its order."""

from __future__ import annotations

import dataclasses
import re

import gymnasium as gym
import numpy as np
import pytest

from vortex_env.config import RewardConfig
from vortex_env.envs.climb_env import VortexClimbEnv
from vortex_env.envs.reward import TERMS, reward_weights

#: RewardConfig fields that are not a term's weight (the terms' scales) [m]
SCALES = ("tracking_scale", "cross_track_scale")


def _table_rows() -> list[list[str]]:
    """The cells of the rows of the env docstring's reward table (header and rule skipped)."""
    doc = VortexClimbEnv.__doc__
    section = doc.split("## Rewards", 1)[1].split("##", 1)[0]
    rows = [line.strip() for line in section.splitlines() if line.strip().startswith("|")]
    cells = [[c.strip() for c in row.strip("|").split("|")] for row in rows]
    assert cells[0][0] == "term" and set(cells[1][0]) <= {"-"}
    return cells[2:]


def test_the_docstring_table_lists_the_terms_in_order():
    assert tuple(row[0] for row in _table_rows()) == TERMS


def test_the_docstring_table_gives_the_default_weights():
    weights = {row[0]: float(row[-1]) for row in _table_rows()}
    assert weights == dict(zip(TERMS, reward_weights(RewardConfig()), strict=True))


def test_reward_config_has_a_weight_for_each_term_and_nothing_else():
    fields = [f.name for f in dataclasses.fields(RewardConfig) if f.name not in SCALES]
    assert fields == list(TERMS)


def test_the_scales_named_in_the_table_are_reward_config_fields():
    named = set(re.findall(r"\b(\w+_scale)\b", " ".join(r[1] for r in _table_rows())))
    assert named == set(SCALES)
    assert named <= {f.name for f in dataclasses.fields(RewardConfig)}


def test_info_rewards_has_the_terms_in_order():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    _, info = env.reset(seed=0)
    assert tuple(info["rewards"]) == TERMS
    _, _, _, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert tuple(info["rewards"]) == TERMS


def _reward(cfg: RewardConfig) -> tuple[float, dict[str, float]]:
    """``step_reward`` of a step where every term is non-zero (a lost path on a scan)."""
    from vortex_env.envs.reward import step_reward
    from vortex_env.envs.step_state import StepState

    step = StepState((0.0,) * 6, 0.0, 0.0, 0.01, 0.3, 0.004, 0.0, 1, 0.0, 0.0, 0.64, True,
                     0.01, 0.002, [0.5, -0.5], [0.0, 0.1], "lost_path")
    return step_reward(step, cfg, 1.5)


@pytest.mark.parametrize("term", TERMS)
def test_each_terms_weight_scales_only_its_term(term):
    """A weight of 0 for one term removes exactly its weighted part from the reward."""
    reward, terms = _reward(RewardConfig())
    zeroed, _ = _reward(RewardConfig(**{term: 0.0}))
    assert zeroed == pytest.approx(reward - getattr(RewardConfig(), term) * terms[term],
                                   abs=1e-12)
