# A second 50 Hz fine-tune, after ppo_fine_ct_hidden_lookahead_50hz.yaml (docs/LEVERS.md):
# its cross-track term five times heavier at half the scale. A lever, off in the shipped files.
base: ppo_fine_ct_hidden_lookahead_50hz.yaml
default:
  train_env: {reward: {cross_track: 5.0, cross_track_scale: 0.0005}}
