# ppo_wall_pulse_lean.yaml with 80 % of the training resets at a turn instead of half: the
# lean starts' policy turns one way at the top of a climb, and from a turn on to the top line
# does not back along it; more of its experience is there. A lever for the moonshot
# (docs/TRAINING.md, "Wall pulse from reward alone"). Train with --scenario wall-pulse.
base: ppo_wall_pulse_lean.yaml
default:
  rsi_prob: 0.8          # 80 % of the training resets start within 2 s before a turn
