# The main job's recipe (ppo.yaml) with the last two actions in the observation (memory: the
# PID's state includes what it commanded). A lever (docs/TRAINING.md, "Levers").
base: ppo.yaml
default:
  memory_prev_actions: 2
