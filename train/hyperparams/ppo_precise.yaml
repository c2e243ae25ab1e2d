# PPO, fine-tuning stage for precision (the third stage of models/ppo_default, docs/TRAINING.md):
# ppo.yaml with a lower learning rate and a sharper cross-track reward in the training envs.
# Use with --init-from: python -m train train --init-from MODEL --hyperparams <this file> ...
default:
  n_envs: 8
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.0001  # ppo.yaml's 3e-4 / 3: refine the loaded policy, do not relearn it
  n_steps: 512
  batch_size: 512
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -1.0   # unused with --init-from (the loaded policy's log-std is kept)
  net_arch: [64, 64]
  normalize_reward: true
  area_scale: [0.2, 1.0]
  train_env:           # gymnasium.make kwargs of the training envs only (evaluation: defaults)
    reward:
      cross_track: 2.0         # 4x the env's default weight (0.5) ...
      cross_track_scale: 0.002  # ... at 2 mm instead of 1 cm: PPO tracks to ~0.3-2 mm
