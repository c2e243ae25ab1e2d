# PPO, the third precision stage of models/ppo_default (docs/TRAINING.md): ppo_precise_1mm.yaml with
# gamma 0.98 instead of 0.995 (a ~50-step horizon: lower-variance advantages for corrections that
# show within a second, as for the residual). Used with --init-from on the stage-4 model
# (runs/ppo_ft3/model.zip; docs/TRAINING.md has the commands).
default:
  n_envs: 8
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.00005
  n_steps: 512
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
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
      cross_track: 4.0         # 8x the env's default weight ...
      cross_track_scale: 0.001  # ... at 1 mm
