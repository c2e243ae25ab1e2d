"""Research experiments reachable from the command line but not needed to use it.

- ``pid_pursuit``: the ``pid+pursuit`` named policy (the PID on scan lines, pursuit at corners);
- ``multi_expert``: ``imitate --expert-for PRESET=POLICY``, one network distilled from several
  experts, each labelling the presets where it is best;
- ``fine_tune``: the ``critic_warmup_steps`` and ``freeze_obs_normalization`` hyperparameters of
  ``train --init-from`` (PPO started from an imitation), as SB3 callbacks;
- ``corner``: ``python -m train.experiments.corner``, what a policy does at a path's first turn
  (how far it slides back or overshoots, how fast it leaves along the new line);
- ``steering``: ``python -m train.experiments.steering``, how a policy steers on a scan line
  with and without sensor noise, and how the robot turns under a held steering difference.

The modules import nothing heavy at package import; ``fine_tune`` imports stable-baselines3.
"""
