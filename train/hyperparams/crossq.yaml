# CrossQ hyperparameters (sb3-contrib names): no target networks, batch-normalised critics;
# sized for a 2-core CPU like tqc.yaml: ~305 fps here against ~100 with 4 envs, batch 256 and
# 256x256 critics (docs/LEVERS.md).
default:
  n_envs: 8            # 8 transitions per gradient step
  vec_env: dummy
  policy: MlpPolicy
  learning_rate: 0.001
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 128
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  policy_delay: 3      # the actor is updated every 3rd critic step
  net_arch: [64, 64]   # actor
  qf_net_arch: [128, 128]  # each critic (CrossQ's paper has 2048 wide: not on this CPU)
  n_critics: 2
  normalize_reward: false
  area_scale: [0.2, 1.0]
