# ppo_wall_pulse.yaml (the wall pulse alone, half of the resets before a turn) with the training
# envs' alignment term on (evaluation: the env's defaults, where it is off). Facing up a wall, a
# turn pays nothing until it is nearly done and costs a slide down the wall at once; the
# alignment term pays for each radian turned towards p_ref's new segment as it is turned. A
# lever for the moonshot (docs/TRAINING.md, "Wall pulse from reward alone"). Train with
# --scenario wall-pulse.
base: ppo_wall_pulse.yaml
default:
  train_env:
    reward:
      alignment: 0.5   # weight of -|segment heading - yaw| / (pi/2), every step
