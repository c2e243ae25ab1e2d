# PPO fine-tuning of models/distilled_pid_ppo (a DAgger distillation: docs/TRAINING.md), which
# gives models/ppo_from_distilled: 100 k steps of critic warm-up (the imitation's critic is
# untrained), the loaded observation statistics kept (a precise imitation does not survive their
# drift), then PPO at lr 3e-6 and clip 0.05 with ppo_precise_gamma098's reward. Longer runs lose
# the walls' precision (docs/TRAINING.md), so the run length is part of the recipe.
default:
  n_envs: 8
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.000003
  n_steps: 512
  batch_size: 512
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  clip_range: 0.05
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [256, 256]
  normalize_reward: true
  critic_warmup_steps: 100000
  freeze_obs_normalization: true
  area_scale: [0.2, 1.0]
  train_env:
    reward:
      cross_track: 4.0
      cross_track_scale: 0.001
