# ppo_wall_pulse_progress.yaml with the drawn starts up to 0.15 m behind p_ref (rsi_lag): the
# state its policy reaches on its own climbs, 11-14 cm late after sliding through the first
# corner, and in which it then loses p_ref at the top; its starts on p_ref never showed it.
# A lever for the moonshot (docs/WALL_PULSE.md). Train with
# --scenario wall-pulse.
base: ppo_wall_pulse_progress.yaml
default:
  rsi_lag: 0.15          # the largest distance [m] a drawn start puts the robot behind p_ref
