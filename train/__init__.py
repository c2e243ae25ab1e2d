"""Training, evaluation and the command line (``python -m train``).

``train.load_policy(spec, env)`` gives a policy with SB3's ``predict()``: ``"pid"`` (and the
other named policies), a shipped model by name (``"ppo_default"``, ...:
``train.shipped_models()``, from any folder) or a model file's path.
"""

from train.policies import load_policy, shipped_models

__all__ = ["load_policy", "shipped_models"]
