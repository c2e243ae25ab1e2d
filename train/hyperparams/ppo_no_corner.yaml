# The main job's recipe (ppo.yaml) without its starts before the turns, and with its rollouts of
# 8 envs x 512 decisions: every training episode starts at the path's beginning. ppo.yaml was
# this until 2026-12-24 (the shipped models of that recipe, and the lever files measured
# against it, are this file's). A lever (docs/LEVERS.md).
base: ppo.yaml
default:
  rsi_prob: 0.0          # no reset starts before a turn
  n_envs: 8              # 8 envs x 512 decisions per rollout (4096 per update, as ppo.yaml)
  n_steps: 512
