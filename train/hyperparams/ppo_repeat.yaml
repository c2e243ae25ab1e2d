# PPO with action repeat: ppo.yaml, the agent deciding every 4th control step (12.5 Hz; the
# action held for 0.08 s) and gamma scaled to the same horizon in seconds (0.995^4 = 0.980).
# timesteps count decisions: 4 control steps each (docs/TRAINING.md, "Levers").
base: ppo.yaml
default:
  action_repeat: 4     # control steps per decision
  gamma: 0.98          # = 0.995^4: the 4 s horizon of ppo.yaml
