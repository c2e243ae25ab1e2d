# PPO hyperparameters (stable-baselines3 names), the main job's recipe. Plain values only; read
# with yaml.safe_load. Keys: an env id, or "default"; a file may start with "base: ppo.yaml" and
# set only the keys that differ (train.recipes.read_hyperparams_file). docs/TRAINING.md has
# what was tried. The agent decides every 4th control step (action_repeat): --timesteps count
# decisions, 4 control steps each. A third of the training resets start just before a turn
# (rsi_prob); ppo_no_corner.yaml is the recipe without them and with 8 envs x 512 rollouts,
# the base of the lever files measured against it.
default:
  n_envs: 16           # envs per rollout: one batched policy call serves all 16
  vec_env: grouped     # 2 worker processes of 8 envs each; the same episodes as `dummy` (all 16
                       # in this process), faster on an idle 2-core machine, slower on a busy one
  policy: MlpPolicy
  action_repeat: 4     # a decision per 4 control steps (12.5 Hz), held for 0.08 s
  learning_rate: 0.0003
  n_steps: 256         # decisions per env per rollout (16 x 256 = 4096 per update; 20 s of robot
                       # per env: a rollout holds 16 stretches of episodes, 8 x 512 held 8 of 41 s)
  batch_size: 512
  n_epochs: 10
  gamma: 0.98          # per decision: 0.995 per control step, a 4 s horizon
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -1.0   # initial exploration noise (std ~0.37 of the action range)
  net_arch: [64, 64]
  normalize_reward: true
  area_scale: [0.2, 1.0]  # training areas: scan lines 20-100 % of the preset's (corners more often)
  rsi_prob: 0.3        # 30 % of the training resets start within 2 s before a turn of > 45 deg
  rsi_start: corner    # (the pulse's corners, the sawtooth's returns); evaluation: the path's start
