# PPO fine-tuning for precision, stage 4 of models/ppo_staged_ideal's recipe (docs/TRAINING.md):
# ppo_precise.yaml with half its learning rate and the cross-track term twice as heavy at half
# the scale. Use with --init-from on the model of stage 3 (ppo_precise.yaml).
base: ppo_precise.yaml
default:
  learning_rate: 0.00005
  train_env:
    reward:
      cross_track: 4.0         # 8x the env's default weight ...
      cross_track_scale: 0.001  # ... at 1 mm
