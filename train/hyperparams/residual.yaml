# Residual-on-PID PPO: the action is the PID's plus residual_scale times the learned correction.
default:
  n_envs: 8            # envs per rollout: one batched policy call serves all 8
  vec_env: dummy       # stepped in turn in this process (faster than subprocesses here)
  policy: MlpPolicy
  learning_rate: 0.0001
  n_steps: 512         # 8 x 512 = 4096 steps per update
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -2.5   # start close to the PID: correction noise std ~0.08 * residual_scale
  net_arch: [64, 64]
  normalize_reward: true
  residual_scale: 0.3  # bound of the correction, fraction of the action range
  train_env:           # gymnasium.make kwargs of the training envs only (evaluation: defaults)
    reward:            # a sharper cross-track term: the PID is already at ~0.2 mm
      cross_track: 1.0
      cross_track_scale: 0.002
