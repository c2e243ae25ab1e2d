# Recurrent PPO hyperparameters (sb3-contrib names): PPO with an LSTM in the actor, the
# values of ppo.yaml otherwise (docs/LEVERS.md, has the fps measured).
default:
  n_envs: 8
  vec_env: dummy
  policy: MlpLstmPolicy
  learning_rate: 0.0003
  n_steps: 512         # 8 x 512 = 4096 steps per update, sequences of up to 512 steps
  batch_size: 512
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  log_std_init: -1.0
  net_arch: [64, 64]   # after the LSTM
  lstm_hidden_size: 64
  n_lstm_layers: 1
  shared_lstm: false
  enable_critic_lstm: false  # the critic sees the observation alone (half the LSTM cost)
  normalize_reward: true
  area_scale: [0.2, 1.0]
