# A 50 Hz fine-tune, after ppo_fine_ct_hidden_lookahead_50hz.yaml (docs/LEVERS.md), in which the
# fine cross-track entry is an observer's estimate of the offset (the readings averaged over
# ~0.5 s while following the heading's motion) instead of the newest reading: the motion
# capture's noise reaches the steering through that entry. A lever, off in the shipped files.
base: ppo_fine_ct_hidden_lookahead_50hz_sharp.yaml
default:
  cross_track_observer_s: 0.5
