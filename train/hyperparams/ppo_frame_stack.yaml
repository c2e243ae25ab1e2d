# ppo_no_corner.yaml (the main job's recipe until 2026-12-24: no starts before the turns) with
# the last 4 observations in the observation, oldest first (memory: what a recurrent policy
# would have to learn to keep, given outright; train/memory.py). A lever (docs/LEVERS.md).
base: ppo_no_corner.yaml
default:
  frame_stack: 4         # the last 4 decisions' observations (0.32 s)
