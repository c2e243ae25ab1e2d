# ppo_wall_pulse_lean.yaml with 80 % of the training resets at a turn instead of half: more of
# the policy's experience where the wall pulse is lost, at the turns. A lever for the moonshot
# (docs/WALL_PULSE.md). Train with --scenario wall-pulse.
base: ppo_wall_pulse_lean.yaml
default:
  rsi_prob: 0.8          # 80 % of the training resets start within 2 s before a turn
