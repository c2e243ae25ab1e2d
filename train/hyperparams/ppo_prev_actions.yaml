# ppo_no_corner.yaml (the main job's recipe until 2026-12-24: no starts before the turns) with
# the last two actions in the observation (memory: the PID's state includes what it
# commanded). A lever (docs/LEVERS.md).
base: ppo_no_corner.yaml
default:
  memory_prev_actions: 2
