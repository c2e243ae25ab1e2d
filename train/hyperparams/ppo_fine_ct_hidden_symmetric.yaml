# ppo_fine_ct_hidden.yaml with a mirror-symmetric policy (train/symmetry.py): the robot's mirror
# image answered with the mirrored action, so that on the line and aligned it steers straight,
# and a left turn learnt is a right turn learnt. A lever, off in the shipped files
# (docs/LEVERS.md).
base: ppo_fine_ct_hidden.yaml
default:
  symmetric_policy: true
  vec_env: dummy       # one process: beside another training on the two cores
