# PPO fine-tuning for precision, stage 3 of models/ppo_staged_ideal's recipe (docs/TRAINING.md):
# ppo_every_step.yaml with a lower learning rate and a sharper cross-track reward in the
# training envs. Use with --init-from: python -m train train --init-from MODEL --hyperparams
# <this file> ... (log_std_init is unused with --init-from: the loaded policy's log-std is kept)
base: ppo_every_step.yaml
default:
  learning_rate: 0.0001  # ppo_every_step.yaml's 3e-4 / 3: refine the loaded policy, do not relearn it
  train_env:           # gymnasium.make kwargs of the training envs only (evaluation: defaults)
    reward:
      cross_track: 2.0         # 4x the env's default weight (0.5) ...
      cross_track_scale: 0.002  # ... at 2 mm instead of 1 cm: PPO tracks to ~0.3-2 mm
