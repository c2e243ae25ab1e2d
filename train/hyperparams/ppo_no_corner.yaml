# The main job's recipe (ppo.yaml) without its starts before the turns: every training episode
# starts at the path's beginning. ppo.yaml was this until 2026-12-24 (the shipped models of
# that recipe, and the lever files measured against it, are this file's).
# A lever (docs/TRAINING.md, "Levers").
base: ppo.yaml
default:
  rsi_prob: 0.0          # no reset starts before a turn
