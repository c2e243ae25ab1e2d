# PPO fine-tuning for precision, stage 5 of models/ppo_staged_ideal's recipe (docs/TRAINING.md):
# ppo_precise_1mm.yaml with gamma 0.98 instead of 0.995 (a ~50-step horizon: lower-variance
# advantages for corrections that show within a second, as for the residual).
# Use with --init-from on the model of stage 4 (ppo_precise_1mm.yaml).
base: ppo_precise_1mm.yaml
default:
  gamma: 0.98
