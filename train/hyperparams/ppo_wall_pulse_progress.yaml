# ppo_wall_pulse_lean_corners.yaml with a training reward that pays for getting along the path
# rather than for standing near p_ref: the progress term at weight 5000 (about 1.6 per step
# while p_ref keeps pace) and the tracking term's reach back at the env's 0.05 m. On the wall
# pulse p_ref waits for the robot (it advances only within task.reach_radius, 2 cm), and with
# the reach widened to 0.25 m a robot standing 5-8 cm from p_ref earned 0.7 per step; here
# standing earns nothing, and completing ranks above failing (pursuit 5,005 against
# ppo_default's 4,027 under this reward). A lever for the moonshot (docs/TRAINING.md, "Wall
# pulse from reward alone"). Train with --scenario wall-pulse.
base: ppo_wall_pulse_lean_corners.yaml
default:
  train_env:
    reward:
      tracking_scale: 0.05   # the env's default reach of the tracking term [m]
      progress: 5000.0       # weight of the trajectory fraction p_ref advanced this step
