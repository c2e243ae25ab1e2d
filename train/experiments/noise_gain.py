"""Which of a learned policy's inputs pass the sensors' noise on to its steering
(docs/TRAINING.md, "The main job, measured").

    python -m train.experiments.noise_gain --policies MODEL[@N] [MODEL ...]
                                           [--scenario paper-sawtooth-ceiling] [--seed 1000]

For each model, one episode with the sensors' noise, deterministic, as ``evaluate`` runs it.
The network's input at every decision is recorded as the model sees it (the env's 28 entries
and the memory entries, normalised by the run's statistics). On the scan steps, for each input
entry ``i``:

- its noise ``n_i``: the standard deviation of its change from one decision to the next,
  divided by sqrt(2), which is the spread of a white noise between decisions (along a scan
  line an entry's signal moves far less in 20-80 ms than its noise);
- its gain ``g_i``: the mean magnitude of the steering's gradient ``|ds / dz_i|`` (``s`` the
  right minus the left wheel command of the deterministic action, before clipping) over up to
  ``--points`` scan decisions spread over the episode;
- ``c_i = g_i n_i``: the steering spread that entry's noise alone gives, to first order.

The root sum of squares of the ``c_i`` predicts the steering's spread on the scan steps, which
is printed beside the measured one (the two differ by what is not noise: the steering's own
answers to the robot's motion, and the gains' spread over the states). The PID is not a
network and has no gradient: its steering spread is in ``train.experiments.steering``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from vortex_env.envs import observation as O

#: scan decisions at which the gradient is taken, by default [-]
DEFAULT_POINTS = 200
#: entries listed per model [-]
TOP = 10


class _Recorder:
    """A model's stand-in that records each input it is asked about (normalised, as the model
    gets it) and answers as the model."""

    def __init__(self, model: Any) -> None:
        self.model, self.inputs = model, []

    def predict(self, observation: np.ndarray, **kwargs: Any) -> Any:
        self.inputs.append(np.array(observation, dtype=np.float32).reshape(-1))
        return self.model.predict(observation, **kwargs)


class _Decisions:
    """``policy`` as ``rollout`` drives it, noting at each of its decisions (a call on which the
    model was asked: ``recorder`` grew) whether the observation was on a scan line and the
    steering chosen (right minus left wheel command, clipped to the action range [-])."""

    def __init__(self, policy: Any, recorder: _Recorder) -> None:
        self.policy, self.recorder, self.scan, self.steer = policy, recorder, [], []

    def reset(self) -> None:
        if hasattr(self.policy, "reset"):
            self.policy.reset()

    def predict(self, observation: np.ndarray, **kwargs: Any) -> Any:
        before = len(self.recorder.inputs)
        action, state = self.policy.predict(observation, **kwargs)
        if len(self.recorder.inputs) > before:
            a = np.clip(np.asarray(action, dtype=float).reshape(-1), -1.0, 1.0)
            self.scan.append(bool(np.asarray(observation).reshape(-1)[O.IS_SCAN] > 0.5))
            self.steer.append(a[1] - a[0])
        return action, state


def learned_core(policy: Any) -> Any:
    """The ``train.policies.LearnedPolicy`` inside a loaded model's wrappers (the decision rate's,
    the memory's: each keeps it as ``inner``); a ``ValueError`` for a policy that has none (the
    PID, a residual policy, whose action is not the network's alone)."""
    from train.policies import LearnedPolicy

    while not isinstance(policy, LearnedPolicy):
        if not hasattr(policy, "inner"):
            raise ValueError(f"{type(policy).__name__} is not a learned model: the noise gain "
                             "needs a network's gradient")
        policy = policy.inner
    if policy.residual is not None:
        raise ValueError("a residual policy's action is the PID's plus the network's: its noise "
                         "gain is not the network's alone")
    return policy


def entry_noise(inputs: np.ndarray, on: np.ndarray) -> np.ndarray:
    """Each column's noise: the standard deviation of its change between consecutive rows that
    are both ``on``, divided by sqrt(2) [the column's unit]. ``inputs``: ``(n, d)``, consecutive
    decisions; ``on``: ``(n,)`` bools (the scan decisions); a ``ValueError`` with fewer than two
    such pairs."""
    inputs, on = np.asarray(inputs, dtype=np.float64), np.asarray(on, dtype=bool)
    if inputs.ndim != 2 or on.shape != inputs.shape[:1]:
        raise ValueError(f"inputs of shape {inputs.shape} and on of shape {on.shape}: need "
                         "(n, d) and (n,)")
    pairs = on[1:] & on[:-1]
    if pairs.sum() < 2:
        raise ValueError(f"{int(pairs.sum())} pairs of consecutive decisions on a scan line; "
                         "need at least 2")
    return np.diff(inputs, axis=0)[pairs].std(axis=0) / math.sqrt(2.0)


def steering_gradients(sb3_policy: Any, inputs: np.ndarray) -> np.ndarray:
    """``ds / dz`` at each row of ``inputs`` ``(n, d)``: the gradient of the deterministic
    action's right minus left wheel command (entries 1 and 0) with respect to the input, by
    torch's autograd through the SB3 policy's ``_predict`` (the action ``predict`` returns,
    before its clipping)."""
    import torch as th

    x = th.as_tensor(np.asarray(inputs, dtype=np.float32)).requires_grad_(True)
    with th.enable_grad():
        action = sb3_policy._predict(x, deterministic=True)
        steer = action[:, 1] - action[:, 0]
        (grad,) = th.autograd.grad(steer.sum(), x)  # rows are independent: one backward pass
    return grad.detach().numpy().astype(np.float64)


def noise_gain(policy_spec: str, scenario: str, seed: int,
               points: int = DEFAULT_POINTS) -> dict[str, Any]:
    """One episode of the model ``policy_spec`` on ``scenario`` (seed ``seed``, the sensors'
    noise on): per input entry its noise, gain and contribution (the module docstring), their
    root sum of squares and the steering's measured spread on the scan decisions [-]."""
    from train.evaluate import make_env, rollout
    from train.policies import load_policy

    if points < 1:
        raise ValueError(f"points={points!r} is out of range; allowed an integer >= 1")
    env = make_env(scenario, noise=True)
    policy = load_policy(policy_spec, env)
    core = learned_core(policy)
    recorder = _Recorder(core.model)
    core.model = recorder
    decisions = _Decisions(policy, recorder)
    try:
        metrics, _ = rollout(env, decisions, seed)
    finally:
        core.model = recorder.model
    scan, steer = np.array(decisions.scan), np.array(decisions.steer)
    inputs = np.array(recorder.inputs)
    try:
        noise = entry_noise(inputs, scan)
    except ValueError as exc:
        raise ValueError(f"{policy_spec!r} on {scenario!r}: {exc}") from None
    rows = np.flatnonzero(scan)
    rows = rows[np.linspace(0, rows.size - 1, min(points, rows.size)).astype(int)]
    gain = np.abs(steering_gradients(recorder.model.policy, inputs[rows])).mean(axis=0)
    contrib = gain * noise
    order = np.argsort(-contrib)
    return {"policy": policy_spec, "scenario": scenario, "seed": seed,
            "end": metrics["termination_reason"],
            "decisions_on_scan": int(scan.sum()),
            "predicted_steer_std": float(np.sqrt(np.sum(contrib ** 2))),
            "measured_steer_std": float(np.std(steer[scan])),
            "entries": [{"entry": int(i), "noise": float(noise[i]), "gain": float(gain[i]),
                         "contribution": float(contrib[i])} for i in order]}


def main(argv: Sequence[str] | None = None) -> None:
    """Print, per model, the inputs whose noise moves its steering most."""
    p = argparse.ArgumentParser(prog="python -m train.experiments.noise_gain",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--policies", nargs="+", required=True, help="model files or shipped names "
                   "(MODEL@N: deciding every N control steps)")
    p.add_argument("--scenario", default="paper-sawtooth-ceiling", help="scenario preset")
    p.add_argument("--seed", type=int, default=1000, help="the episode's seed")
    p.add_argument("--points", type=int, default=DEFAULT_POINTS,
                   help="scan decisions at which the gradient is taken")
    args = p.parse_args(argv)
    try:
        results = [noise_gain(spec, args.scenario, args.seed, args.points)
                   for spec in args.policies]
    except ValueError as exc:
        p.error(str(exc))
    for r in results:
        print(f"\n{r['policy']} on {r['scenario']}, seed {r['seed']} ({r['end']}, "
              f"{r['decisions_on_scan']} scan decisions): steering spread predicted "
              f"{r['predicted_steer_std']:.3f}, measured {r['measured_steer_std']:.3f}")
        print("| entry | noise n [-] | gain abs(ds/dz) [-] | n x gain [-] |")
        print("|---|---|---|---|")
        for e in r["entries"][:TOP]:
            print(f"| {e['entry']} | {e['noise']:.4f} | {e['gain']:.3f} | "
                  f"{e['contribution']:.4f} |")


if __name__ == "__main__":
    main()
