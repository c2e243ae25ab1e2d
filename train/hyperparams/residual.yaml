# Residual-on-PID PPO: the action is the PID's plus residual_scale times the learned correction.
default:
  n_envs: 8            # envs per rollout: one batched policy call serves all 8
  vec_env: dummy       # stepped in turn in this process (faster than subprocesses here)
  policy: MlpPolicy
  learning_rate: 0.0001
  n_steps: 512         # 8 x 512 = 4096 steps per update
  batch_size: 512
  n_epochs: 10
  gamma: 0.98          # a correction's effect on the cross-track error shows within ~1 s: a short
                       # horizon (50 steps) gives lower-variance advantages than 0.995
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -3.0   # start close to the PID: correction noise std ~0.05 * residual_scale
  net_arch: [64, 64]
  normalize_reward: true
  residual_scale: 0.05 # bound of the correction, fraction of the action range (0.1: 0.137 mm)
  area_scale: [0.2, 1.0]  # training areas: scan lines 20-100 % of the preset's
  train_env:           # gymnasium.make kwargs of the training envs only (evaluation: defaults)
    reward:            # a sharper cross-track term (the PID is at ~0.1-0.3 mm) and a weaker
      cross_track: 2.0       # pull towards p_ref, which the PID lags on purpose (2-5 cm);
      cross_track_scale: 0.001  # 1 mm; 2 mm with gamma 0.995 did not beat the PID
      tracking: 0.2
