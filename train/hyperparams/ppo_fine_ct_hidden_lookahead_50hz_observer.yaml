# A 50 Hz fine-tune (`--init-from` a model of ppo_fine_ct_hidden_lookahead_50hz.yaml or of its
# _sharp file; docs/LEVERS.md): the _sharp file's training reward, with the fine cross-track
# entry an observer's estimate of the offset (the readings averaged over ~0.5 s while following
# the heading's motion) instead of the newest reading, since the motion capture's noise reaches
# the steering through that entry. A lever, off in the shipped files.
base: ppo_fine_ct_hidden_lookahead_50hz_sharp.yaml
default:
  cross_track_observer_s: 0.5
