# PPO with reference-state initialisation: ppo_every_step.yaml, plus 80 % of the training
# resets started at a uniformly drawn trajectory point (docs/LEVERS.md).
base: ppo_every_step.yaml
default:
  rsi_prob: 0.8          # 80 % of training resets start part-way along the path
  rsi_start: random      # at a uniformly drawn trajectory point
