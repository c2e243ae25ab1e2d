# ppo_no_corner.yaml (the main job's recipe until 2026-12-24: no starts before the turns) with a
# longer horizon for episodes of 1,000-1,750 decisions: gamma 0.995 per decision (a 16 s
# horizon: 0.99875 per control step) against 0.98 (4 s), and GAE's lambda 0.98 against 0.95,
# so that a return or a corner seconds ahead weighs in the advantage. A lever (docs/LEVERS.md).
base: ppo_no_corner.yaml
default:
  gamma: 0.995           # per decision (0.08 s): 1 / (1 - gamma) = 200 decisions, 16 s
  gae_lambda: 0.98
