# ppo_wall_pulse_catch_up_alignment.yaml with the turn starts' heading drawn within +-0.5 rad
# of their segment (the env's default: +-0.05). Facing straight up the wall a 2 s full spin
# turns the robot 0.05 rad, leaning 27 deg into the turn 1.9 rad (the turn probe's --lean):
# starts that lean show the policy turns that work, and the alignment term pays for them
# (docs/WALL_PULSE.md). A lever for the moonshot. Train with
# --scenario wall-pulse.
base: ppo_wall_pulse_catch_up_alignment.yaml
default:
  rsi_yaw_jitter: 0.5    # half-width of the drawn starts' heading offset [rad]
