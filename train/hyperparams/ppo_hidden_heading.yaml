# ppo.yaml with the heading error (entry 8, the bearing of p_ref) hidden from the policy: the
# bearing of a p_ref within a millimetre swings by radians for a tenth of a millimetre
# sideways and jumps between +pi and -pi when p_ref falls behind the robot, and the main job's
# policy steers on it as on a relay (train.memory; docs/TRAINING.md, "What the limit cycle is").
# A lever, off in the shipped files.
base: ppo.yaml
default:
  hide_entries: [8]    # the policy sees entry 8 as 0; p_ref's body x, y (entries 0-1) stay
