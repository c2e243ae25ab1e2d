# The main job's recipe (ppo.yaml) with a mirror-symmetric policy (train/symmetry.py): the
# robot's mirror image answered with the mirrored action, a left turn learnt a right turn learnt.
# A lever, off in the shipped files (docs/LEVERS.md).
base: ppo.yaml
default:
  symmetric_policy: true
