"""Small hyperparameter files so training smoke tests take seconds."""

import pytest

TINY_PPO = """default:
  n_envs: 1
  n_steps: 64
  batch_size: 64
  n_epochs: 1
  net_arch: [16, 16]
"""
TINY_SAC = """default:
  n_envs: 1
  buffer_size: 1000
  learning_starts: 64
  batch_size: 32
  net_arch: [16, 16]
"""


@pytest.fixture
def tiny_hp(tmp_path):
    def make(algo: str):
        path = tmp_path / f"{algo}.yaml"
        path.write_text(TINY_SAC if algo == "sac" else TINY_PPO)
        return str(path)

    return make


@pytest.fixture(scope="session")
def tiny_hp_text():
    """The small hyperparameter files' text by algorithm, for module-scoped fixtures."""
    return {"ppo": TINY_PPO, "sac": TINY_SAC}
