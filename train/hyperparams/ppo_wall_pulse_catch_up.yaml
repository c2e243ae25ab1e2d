# ppo_wall_pulse.yaml (the wall pulse alone, half of the resets before a turn) with the training
# envs' tracking term reaching 0 at 0.25 m from p_ref instead of 0.05 m (evaluation: the env's
# defaults). With 0.05 m, a robot that falls behind p_ref on a climb is past the term's reach
# within a second and sees no gain from catching up until p_ref is lost at 0.30 m; with 0.25 m
# the term pays for closing the distance all the way. A lever for the moonshot (docs/WALL_PULSE.md). Train with --scenario wall-pulse.
base: ppo_wall_pulse.yaml
default:
  train_env:
    reward:
      tracking_scale: 0.25   # tracking error at which the tracking term reaches 0 [m]
