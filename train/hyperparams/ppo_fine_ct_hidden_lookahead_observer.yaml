# ppo_fine_ct_hidden_lookahead.yaml with the fine cross-track entry from an observer of the
# offset (the readings averaged over ~0.5 s while following the heading's motion) instead of
# the newest reading: the motion capture's noise reaches the steering through that entry
# (docs/LEVERS.md). A lever, off in the shipped files.
base: ppo_fine_ct_hidden_lookahead.yaml
default:
  cross_track_observer_s: 0.5
