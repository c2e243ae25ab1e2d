# ppo_wall_pulse_progress.yaml with the turn starts' heading jitter narrowing from +-0.5 rad to
# the env's +-0.05 over the first 4 M decisions: turns are first learnt from starts that lean
# into them (where a full spin turns the robot 36 times as far as facing straight up the
# wall), then from starts ever closer to how the robot arrives from its own climb. A lever for
# the moonshot (docs/WALL_PULSE.md). Train with --scenario
# wall-pulse.
base: ppo_wall_pulse_progress.yaml
default:
  rsi_yaw_jitter_end: 0.05        # the jitter's half-width after the narrowing [rad]
  rsi_yaw_anneal_steps: 4000000   # decisions over which it narrows linearly
