# ppo_wall_pulse_catch_up.yaml (the wall pulse alone, the tracking term reaching 0 at 0.25 m)
# with the training envs' alignment term on (evaluation: the env's defaults, where it is off).
# Facing up a wall, a turn pays nothing until it is nearly done and costs a slide down the wall
# at once; the alignment term pays for each radian turned towards p_ref's new segment as it is
# turned. The catch-up term for the climbs, the alignment term for the turns at their ends. A
# lever for the moonshot (docs/WALL_PULSE.md). Train with
# --scenario wall-pulse.
base: ppo_wall_pulse_catch_up.yaml
default:
  train_env:
    reward:
      alignment: 0.5   # weight of -|segment heading - yaw| / (pi/2), every step
