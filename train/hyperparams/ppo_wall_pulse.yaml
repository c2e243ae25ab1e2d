# ppo_no_corner.yaml (8 envs x 512 decisions per rollout, as measured) for the wall pulse
# alone (the moonshot: docs/WALL_PULSE.md): half of the training
# resets start within 2 s before a turn (the climbs and descents between scan lines, where
# every policy from reward lost the path), the other half at the path's start. Train with
# --scenario wall-pulse.
base: ppo_no_corner.yaml
default:
  rsi_prob: 0.5          # half of the training resets start before a turn
  rsi_start: corner
