# SAC hyperparameters (stable-baselines3 names).
default:
  n_envs: 1
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.005
  gamma: 0.995
  train_freq: 1
  gradient_steps: 1
  net_arch: [64, 64]
  normalize_reward: false
