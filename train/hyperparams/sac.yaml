# SAC hyperparameters (stable-baselines3 names): the update budget of tqc.yaml, so that the
# off-policy algorithms train the same number of steps in the same wall-clock time (one
# gradient step per 8 transitions; at SB3's one per transition SAC trains ~100 steps/s here).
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
  net_arch: [64, 64]
  normalize_reward: false
  area_scale: [0.2, 1.0]
