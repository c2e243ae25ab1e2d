# ppo_wall_pulse_catch_up_alignment.yaml with a lost path (or any failure) costing 200 instead
# of 50 in the training envs (evaluation: the env's defaults). A lever for the moonshot
# (docs/WALL_PULSE.md). Train with --scenario wall-pulse.
base: ppo_wall_pulse_catch_up_alignment.yaml
default:
  train_env:
    reward:
      terminal: 200.0   # weight of the -1 paid on lost_path, detached, ... (the env's: 50)
