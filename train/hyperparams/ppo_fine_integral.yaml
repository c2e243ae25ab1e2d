# ppo_fine.yaml with the leaky cross-track integral (tau = 3 s), its mean I / tau given on the
# same fine scale as the cross-track (train.memory): the information of the PID's integrator,
# at a resolution VecNormalize alone would not give it (the integral's spread over training is
# ~0.1 m s, a 0.2 mm offset held for 3 s is 0.6 mm s). A lever (docs/LEVERS.md).
base: ppo_fine.yaml
default:
  memory_ct_integral_s: 3.0    # I += dt (ct - I / 3 s) [m s]; entries I and asinh(I / (3 s * 0.5 mm))
