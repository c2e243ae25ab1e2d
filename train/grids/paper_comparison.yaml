# The README comparison: PID vs PPO vs residual-on-PID over the scenario mix, 5 seeds each
# (seeds 0-4, as `python -m train compare --episodes 5`).
#
#   python -m train sweep --grid paper_comparison                  # the shipped models
#   python -m train sweep --grid paper_comparison --learned train  # train them (budget below)
#
# With the shipped models: 60 episodes, about 1 minute on 2 cores. With --learned train: two
# trials of 400k steps, one CPU each, side by side, then their evaluation: about 15-20 minutes on
# 2 cores (measured: see docs/SWEEPS.md).
name: paper_comparison
description: PID vs PPO vs residual on the four presets, 5 seeds
out: runs/sweeps/paper_comparison
learned: model        # model: evaluate the files below; train: train with the 'train' budget
scenarios: [paper-sawtooth-ceiling, paper-pulse-floor, wall-sawtooth, wall-pulse]
seeds: {start: 0, count: 5}
algorithms:
  - pid
  - algo: ppo
    model: ppo_default            # a shipped model's name, or a file
    train:
      timesteps: 400000
      seeds: [0]
      n_envs: 1           # one CPU per trial: both trials train at once on 2 cores
      eval_freq: 100000   # SB3 evaluation (reported to Ray Tune as training goes)
      checkpoint_freq: 50000
  - algo: residual
    model: residual_default
    train:
      timesteps: 400000
      seeds: [0]
      n_envs: 1
      eval_freq: 100000
      checkpoint_freq: 50000
