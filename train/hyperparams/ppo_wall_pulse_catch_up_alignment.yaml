# ppo_wall_pulse_catch_up.yaml (the wall pulse alone, the tracking term reaching 0 at 0.25 m)
# with the training envs' alignment term on, as in ppo_wall_pulse_alignment.yaml: the catch-up
# term for the climbs, the alignment term for the turns at their ends. A lever for the
# moonshot (docs/TRAINING.md, "Wall pulse from reward alone"). Train with --scenario wall-pulse.
base: ppo_wall_pulse_catch_up.yaml
default:
  train_env:
    reward:
      alignment: 0.5   # weight of -|segment heading - yaw| / (pi/2), every step
