# PPO hyperparameters (stable-baselines3 names). Plain values only; read with yaml.safe_load.
# Keys: an env id, or "default". See docs/TRAINING.md for what was tried.
default:
  n_envs: 2            # parallel envs (SubprocVecEnv when > 1)
  policy: MlpPolicy
  learning_rate: 0.0003
  n_steps: 2048        # rollout length per env
  batch_size: 256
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
