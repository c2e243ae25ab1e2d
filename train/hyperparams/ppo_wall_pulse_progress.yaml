# ppo_wall_pulse_lean_corners.yaml with a training reward that ranks lasting to the path's end
# above everything else, and pays nothing for stopping short of it: the progress term at weight
# 5000 and the tracking term's reach back at the env's 0.05 m. The wall pulse's p_ref runs on
# time (one trajectory point per step), so the progress term pays 5000 / 2754 = 1.8 per step
# while the episode lasts, until p_ref reaches the path's end; there it stops, and so does the
# term. With the reach widened to 0.25 m, ppo_wall_pulse_lean_corners earned 0.7 per step
# standing 7-8 cm short of the end, outside the 3 cm that completes the path (which pays +20
# once). Under this file's training reward (with the alignment term of its base) pursuit,
# which completes, scores 4,595 and ppo_default, which is lost at the top of the climb, 3,880
# (the default reward: 10 and 1,116). A lever for the moonshot (docs/WALL_PULSE.md). Train with --scenario wall-pulse.
base: ppo_wall_pulse_lean_corners.yaml
default:
  train_env:
    reward:
      tracking_scale: 0.05   # the env's default reach of the tracking term [m]
      progress: 5000.0       # weight of the trajectory fraction p_ref advanced this step
