"""A mirror-symmetric PPO policy: the robot's mirror image is answered with the mirrored action.

The robot is left-right symmetric, and so is its task on a floor or a ceiling: the mirror image
of a state (in the robot's body x axis) is a state of the mirrored path, whose right action is
the mirrored one (the left and right wheel commands swapped). A network has no reason to be
exactly so: its steering's zero can sit a little off the line, a steady offset of a fraction of
a millimetre that the env's reward hardly charges for (docs/LEVERS.md). ``SymmetricPolicy``
makes it exact by construction: its action mean and value are

    mean(o) = (f(o) + P f(M o)) / 2,        V(o) = (v(o) + v(M o)) / 2

with ``f``, ``v`` SB3's MLP actor and critic, ``M`` the mirror of the (normalised) observation
and ``P`` the swap of the wheel commands; the two wheels' exploration noise is the same. So a
robot exactly on the line and aligned, with no sideways disturbance, is steered straight.

Hyperparameter key ``symmetric_policy`` (``true``; PPO only, without gSDE). Its observation
statistics (``MirrorRunningMeanStd``) are those of the observations and their mirror images
together, so that a mirrored observation normalises to the mirrored normalised one; a run
started from a model without the key (``--init-from``) has the model's statistics made so
and its first layers changed to give the same outputs on them (``adopt_statistics``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy, BaseModel
from stable_baselines3.common.running_mean_std import RunningMeanStd

from train.memory import MemorySpec
from vortex_env.envs import observation as O


def mirror_map(spec: MemorySpec, n_act: int) -> tuple[list[float], list[int]]:
    """``(signs, perm)`` of the policy's observation (the env's entries with ``spec``'s memory
    entries, ``train.memory``'s layout): its mirror image is ``signs * obs[perm]``. The frames
    mirror as the env's observation (``O.MIRROR_SIGNS``), the previous actions swap their wheel
    commands, the integral and the fine entries (signed offsets and a sine) change sign, and of
    the look-ahead direction (body x, y) the y entry."""
    signs: list[float] = list(O.MIRROR_SIGNS) * spec.frame_stack
    perm: list[int] = list(range(O.SIZE * spec.frame_stack))
    wheels = action_perm(n_act)
    for _ in range(spec.prev_actions):
        start = len(perm)
        perm.extend(start + j for j in wheels)
        signs.extend([1.0] * n_act)
    n_odd = (int(spec.ct_integral_s > 0) + int(spec.fine_cross_track_m > 0)
             + int(spec.fine_cross_track_m > 0 and spec.ct_integral_s > 0)
             + int(spec.fine_heading_rad > 0))
    perm.extend(range(len(perm), len(perm) + n_odd))
    signs.extend([-1.0] * n_odd)
    if spec.lookahead_direction_m > 0:
        perm.extend(range(len(perm), len(perm) + 2))
        signs.extend([1.0, -1.0])
    return signs, perm


def action_perm(n_act: int) -> list[int]:
    """The mirrored action's order: the wheel commands swapped, a throttle (``adhesion="agent"``,
    the third entry) kept."""
    if n_act not in (2, 3):
        raise ValueError(f"a symmetric policy needs 2 or 3 actions (wheels, throttle), not {n_act}")
    return [1, 0, 2][:n_act]


class MirrorRunningMeanStd(RunningMeanStd):
    """SB3's running mean and variance of the observations and their mirror images together
    (``signs * obs[perm]``): a mirrored observation normalises to the mirrored normalised one
    (the odd entries' mean is 0; entries swapped by ``perm`` share their statistics)."""

    def __init__(self, signs: list[float], perm: list[int], epsilon: float = 1e-4,
                 shape: tuple[int, ...] = ()) -> None:
        super().__init__(epsilon=epsilon, shape=shape)
        self.signs, self.perm = np.asarray(signs, dtype=np.float64), np.asarray(perm)

    def update(self, arr: np.ndarray) -> None:
        arr = np.asarray(arr, dtype=np.float64)
        super().update(np.concatenate([arr, arr[:, self.perm] * self.signs]))

    @classmethod
    def from_stats(cls, rms: RunningMeanStd, signs: list[float], perm: list[int]
                   ) -> MirrorRunningMeanStd:
        """The statistics ``rms`` (of observations alone) as those of the observations and their
        mirror images in equal numbers: the mixture's mean and variance."""
        out = cls(signs, perm, shape=rms.mean.shape)
        mean_m = rms.mean[out.perm] * out.signs
        out.mean = 0.5 * (rms.mean + mean_m)
        second = 0.5 * (rms.var + rms.mean ** 2 + rms.var[out.perm] + mean_m ** 2)
        out.var = second - out.mean ** 2
        out.count = rms.count
        return out


def adopt_statistics(policy: ActorCriticPolicy, old: RunningMeanStd, new: RunningMeanStd,
                     epsilon: float = 1e-8) -> None:
    """Change the first layer of ``policy``'s actor and critic so that on observations
    normalised with ``new`` they compute what they computed on the same observations
    normalised with ``old`` (VecNormalize's ``(x - mean) / sqrt(var + epsilon)``; its clipping
    at +-10 aside). ``z_old = a * z_new + c`` entry by entry, so ``W z_old + b = (W a) z_new +
    (b + W c)``."""
    sd_old, sd_new = np.sqrt(old.var + epsilon), np.sqrt(new.var + epsilon)
    a = th.as_tensor(sd_new / sd_old, dtype=th.float32)
    c = th.as_tensor((new.mean - old.mean) / sd_old, dtype=th.float32)
    with th.no_grad():
        for net in (policy.mlp_extractor.policy_net, policy.mlp_extractor.value_net):
            first = net[0]
            first.bias += first.weight @ c
            first.weight *= a


class SymmetricPolicy(ActorCriticPolicy):
    """SB3's ``ActorCriticPolicy`` (an MLP actor and critic, a diagonal Gaussian) made
    mirror-symmetric (the module docstring).

    Args:
        obs_signs, obs_perm: the mirror of the observation, ``signs * obs[perm]``
            (:func:`mirror_map`).
        act_perm: the mirrored action's order (:func:`action_perm`).
        *args, **kwargs: as ``ActorCriticPolicy``.
    """

    def __init__(self, *args: Any, obs_signs: list[float], obs_perm: list[int],
                 act_perm: list[int], **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("symmetric_policy needs a diagonal Gaussian (use_sde: false)")
        n_obs, n_act = self.observation_space.shape[0], self.action_space.shape[0]
        if len(obs_signs) != n_obs or sorted(obs_perm) != list(range(n_obs)):
            raise ValueError(f"obs_signs/obs_perm must mirror the {n_obs} observation entries")
        if sorted(act_perm) != list(range(n_act)):
            raise ValueError(f"act_perm={act_perm!r} must order the {n_act} action entries")
        # plain tensors, not buffers: the state dict stays SB3's (--init-from a plain model)
        self._signs = th.tensor(obs_signs, dtype=th.float32)
        self._perm = th.tensor(obs_perm, dtype=th.long)
        self._act_perm = th.tensor(act_perm, dtype=th.long)

    def _constructor_parameters(self) -> dict[str, Any]:
        data = super()._constructor_parameters()
        data.update(obs_signs=self._signs.tolist(), obs_perm=self._perm.tolist(),
                    act_perm=self._act_perm.tolist())
        return data

    def mirror(self, obs: th.Tensor) -> th.Tensor:
        """The mirror image of a batch of (normalised) observations."""
        return obs[..., self._perm] * self._signs

    def _both(self, obs: th.Tensor, extractor: Any) -> th.Tensor:
        obs = BaseModel.extract_features(self, obs, extractor)
        return th.cat([obs, self.mirror(obs)])

    def _mean(self, obs: th.Tensor) -> th.Tensor:
        latent = self.mlp_extractor.forward_actor(self._both(obs, self.pi_features_extractor))
        mean = self.action_net(latent)
        n = mean.shape[0] // 2
        return 0.5 * (mean[:n] + mean[n:][..., self._act_perm])

    def _distribution(self, obs: th.Tensor) -> DiagGaussianDistribution:
        log_std = 0.5 * (self.log_std + self.log_std[self._act_perm])
        return self.action_dist.proba_distribution(self._mean(obs), log_std)

    def predict_values(self, obs: th.Tensor) -> th.Tensor:
        latent = self.mlp_extractor.forward_critic(self._both(obs, self.vf_features_extractor))
        values = self.value_net(latent)
        n = values.shape[0] // 2
        return 0.5 * (values[:n] + values[n:])

    def forward(self, obs: th.Tensor, deterministic: bool = False
                ) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        distribution = self._distribution(obs)
        actions = distribution.get_actions(deterministic=deterministic)
        log_prob = distribution.log_prob(actions)
        actions = actions.reshape((-1, *self.action_space.shape))
        return actions, self.predict_values(obs), log_prob

    def evaluate_actions(self, obs: th.Tensor, actions: th.Tensor
                         ) -> tuple[th.Tensor, th.Tensor, th.Tensor | None]:
        distribution = self._distribution(obs)
        return self.predict_values(obs), distribution.log_prob(actions), distribution.entropy()

    def get_distribution(self, obs: th.Tensor) -> DiagGaussianDistribution:
        return self._distribution(obs)


def symmetric_policy_kwargs(spec: MemorySpec, n_act: int) -> dict[str, Any]:
    """``SymmetricPolicy``'s own keyword arguments for a model with ``spec``'s memory entries."""
    signs, perm = mirror_map(spec, n_act)
    return {"obs_signs": signs, "obs_perm": perm, "act_perm": action_perm(n_act)}
