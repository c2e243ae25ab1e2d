# ppo_hidden_heading.yaml with the fine-scaled cross-track and its leaky integral (as
# ppo_fine_integral.yaml, without the fine heading entry), for the hidden-heading policy's
# steady offset of 0.3-0.4 mm. A lever, off in the shipped files (docs/LEVERS.md).
base: ppo_hidden_heading.yaml
default:
  fine_cross_track_m: 0.0005   # asinh(ct / 0.5 mm)
  memory_ct_integral_s: 3.0    # I += dt (ct - I / 3 s) [m s], its mean on the same fine scale
