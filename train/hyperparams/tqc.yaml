# TQC hyperparameters (sb3-contrib names), sized for a 2-core CPU: small networks and one
# gradient step per 4 transitions (docs/TRAINING.md, "Levers", has the fps measured).
default:
  n_envs: 4            # 4 envs stepped in this process: 4 transitions per gradient step
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.005
  gamma: 0.99          # a 2 s horizon (100 steps)
  train_freq: 1        # one update round per vector step ...
  gradient_steps: 1    # ... of one gradient step: update ratio 1/4
  net_arch: [64, 64]   # actor
  qf_net_arch: [128, 128]  # each critic
  n_critics: 2
  n_quantiles: 25
  top_quantiles_to_drop_per_net: 2
  normalize_reward: false
  area_scale: [0.2, 1.0]
