# The 50 Hz fine-tune of a ppo_fine_ct_hidden_lookahead.yaml model (docs/LEVERS.md):
#   python -m train train --init-from RUN/model.zip --hyperparams THIS --timesteps 600000
# deciding on every control step, a longer horizon, the learning rate falling to 0, the
# observation statistics of the model kept, and a training reward that pays for the line's
# last tenth of a millimetre. A lever, off in the shipped files.
base: ppo_fine_ct_hidden_lookahead.yaml
default:
  action_repeat: 1
  gamma: 0.995
  learning_rate: 0.0001
  learning_rate_final: 0.0
  freeze_obs_normalization: true
  train_env: {reward: {cross_track: 2.0, cross_track_scale: 0.001}}   # 0.2 per step at 0.1 mm
