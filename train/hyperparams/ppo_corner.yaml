# The main job's recipe (ppo.yaml) with reference-state initialisation at the turns: 30 % of the
# training resets start within 2 s before a change of the direction of travel by more than 45°
# (the pulse's corners, the sawtooth's returns), where the main job's PPO loses the walls'
# paths (docs/TRAINING.md, "Levers": over three training seeds one completes every episode the
# PID completes, models/ppo_corner; the others do worse than ppo.yaml's). The evaluation starts
# at the path's beginning.
base: ppo.yaml
default:
  rsi_prob: 0.3          # 30 % of training resets start before a turn
  rsi_start: corner
