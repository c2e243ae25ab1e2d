# ppo_fine_ct_hidden_lookahead.yaml with integral action on the cross-track offset and the
# observer's estimate of it (docs/LEVERS.md): the steering's dead zone (quantised, mismatched
# wheels: no turn for small differences of the wheel commands on some episodes) holds a policy
# without integral action off the line. The integral leaks over 30 s, restarts on each new
# segment, stops outside 1 mm of the line (a corner's transient), and is shown as I / 3 s on
# the fine cross-track's scale. A lever, off in the shipped files. Seed 0, 2.5 M decisions:
# 3, 0, 3, 0, the ceiling at 0.23 mm, the floor pulse lost to tether_twist (docs/LEVERS.md).
base: ppo_fine_ct_hidden_lookahead.yaml
default:
  cross_track_observer_s: 0.5     # the fine cross-track entry: an observer's estimate
  memory_ct_integral_s: 30.0      # I += dt (ct - I / 30 s) [m s] ...
  memory_ct_integral_reset: true  # ... from 0 on each new segment ...
  memory_ct_integral_band_m: 0.001  # ... while |ct| < 1 mm
  fine_integral_s: 3.0            # shown as asinh(I / (3 s * 0.5 mm))
