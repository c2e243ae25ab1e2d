# PPO deciding on every control step: the main job's recipe until 2026-12-23 (ppo.yaml is now
# this with action repeat), and the base of the RSI and fine-tuning files measured with it.
# Stable-baselines3 names; plain values only (docs/TRAINING.md, "Hyperparameters").
default:
  n_envs: 8            # envs per rollout: one batched policy call serves all 8
  vec_env: dummy       # stepped in turn in this process (faster than subprocesses here)
  policy: MlpPolicy
  learning_rate: 0.0003
  n_steps: 512         # rollout length per env (8 x 512 = 4096 steps per update)
  batch_size: 512
  n_epochs: 10
  gamma: 0.995         # long episodes (4,000-7,000 steps): a long horizon
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -1.0   # initial exploration noise (std ~0.37 of the action range)
  net_arch: [64, 64]
  normalize_reward: true
  area_scale: [0.2, 1.0]  # training areas: scan lines 20-100 % of the preset's (corners more often)
