# TQC hyperparameters (sb3-contrib names), sized for a 2-core CPU: small networks, batch 128 and
# one gradient step per 8 transitions: ~365 fps here against ~105 with 4 envs, batch 256 and
# 128x128 critics, and ~25 at sb3-contrib's defaults (docs/LEVERS.md).
default:
  n_envs: 8            # 8 envs stepped in this process: 8 transitions per gradient step
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 128
  tau: 0.005
  gamma: 0.99          # a 2 s horizon (100 steps)
  train_freq: 1        # one update round per vector step ...
  gradient_steps: 1    # ... of one gradient step: update ratio 1/8
  net_arch: [64, 64]   # actor
  qf_net_arch: [64, 64]  # each critic
  n_critics: 2
  n_quantiles: 25
  top_quantiles_to_drop_per_net: 2
  normalize_reward: false
  area_scale: [0.2, 1.0]
