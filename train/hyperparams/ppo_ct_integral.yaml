# ppo_no_corner.yaml (the main job's recipe until 2026-12-24: no starts before the turns) with
# a memory of the cross-track error in the observation: a leaky integral of it
# (train/memory.py), the information the PID's integral line of sight has. A memoryless policy
# cannot tell a steady offset (the servos' gain mismatch holds a P loop 0.2-0.4 mm off the
# line) from noise (docs/LEVERS.md).
base: ppo_no_corner.yaml
default:
  memory_ct_integral_s: 5.0   # I += dt (ct - I / 5 s) [m s], dt = one decision (0.08 s)
