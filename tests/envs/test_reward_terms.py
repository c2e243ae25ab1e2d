"""The reward's terms have one list: ``reward.TERMS``. The env docstring's reward table, the
weights of ``RewardConfig`` and ``info["rewards"]`` must name the same terms, in its order."""

from __future__ import annotations

import dataclasses
import math
import re
from types import SimpleNamespace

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
                     0.01, 0.002, [0.5, -0.5], [0.0, 0.1], "lost_path", alignment_error=0.4)
    return step_reward(step, cfg, 1.5)


@pytest.mark.parametrize("term", TERMS)
def test_each_terms_weight_scales_only_its_term(term):
    """A weight of 0 for one term removes exactly its weighted part from the reward."""
    reward, terms = _reward(RewardConfig())
    zeroed, _ = _reward(RewardConfig(**{term: 0.0}))
    assert zeroed == pytest.approx(reward - getattr(RewardConfig(), term) * terms[term],
                                   abs=1e-12)


def test_alignment_term_is_the_weighted_share_of_its_error():
    """alignment_error pi/4 at weight 2: the term is -(pi/4) / (pi/2) = -0.5 and the reward
    is 2 * 0.5 = 1.0 lower than with the term off."""
    from vortex_env.envs.reward import step_reward
    from vortex_env.envs.step_state import StepState

    def reward(weight: float) -> tuple[float, dict[str, float]]:
        step = StepState((0.0,) * 6, 0.0, 0.0, 0.01, 0.3, 0.004, 0.0, 1, 0.0, 0.0, 0.64, False,
                         0.0, 0.0, [0.0, 0.0], [0.0, 0.0], alignment_error=math.pi / 4)
        return step_reward(step, RewardConfig(alignment=weight), 1.5)

    (on, terms), (off, _) = reward(2.0), reward(0.0)
    assert terms["alignment"] == pytest.approx(-0.5, abs=1e-15)
    assert on - off == pytest.approx(-1.0, abs=1e-12)


@pytest.mark.parametrize(("yaw", "want"), [
    (math.pi / 2, 0.0),                    # along the segment (heading +pi/2)
    (math.pi / 2 + 0.3, 0.3),              # 0.3 rad off it
    (-math.pi / 2 + 0.2, 0.2),             # backwards along it, 0.2 rad off: the filter
    (0.0, math.pi / 2),                    # across it: the largest error
    (math.pi / 2 + 2 * math.pi - 0.1, 0.1),  # a turn further round
])
def test_alignment_error_is_the_filtered_angle_to_p_refs_segment(yaw, want):
    from vortex_env.envs.episode import alignment_error

    task = SimpleNamespace(view=SimpleNamespace(seg_heading=[0.0, math.pi / 2], seg=[0, 0, 1]),
                           idx=2)
    assert alignment_error(task, yaw) == pytest.approx(want, abs=1e-12)


def test_env_pays_the_alignment_term_of_the_robots_yaw():
    """The step's term is -|segment heading - yaw| / (pi/2) of the true yaw in ``info``."""
    env = gym.make("vortex_env:VortexSawtooth-v0", reward={"alignment": 1.0})
    env.reset(seed=2)
    for _ in range(150):  # past the spin-up hold, turning left
        _, _, _, _, info = env.step(np.array([0.3, 0.6], dtype=np.float32))
    task = env.unwrapped.task
    e = abs((task.view.seg_heading[task.view.seg[task.idx]] - info["yaw"] + math.pi)
            % (2 * math.pi) - math.pi)
    e = min(e, math.pi - e)
    assert e > 0.01  # the robot has turned off its start heading
    assert info["rewards"]["alignment"] == pytest.approx(-e / (math.pi / 2), abs=1e-12)
