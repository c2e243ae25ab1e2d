# The moonshot's best training reward and starts (ppo_wall_pulse_progress.yaml) with an
# off-policy learner: SAC keeps every transition in its replay buffer, so the few turns at the
# top of a climb that work are replayed many times instead of used for one PPO update. The
# reward and starts as in ppo_wall_pulse_progress.yaml: 80 % of the training resets within 2 s
# before a turn, their heading within +-0.5 rad; the progress term at 5000, the alignment term
# at 0.5. A decision per 4 control steps, as the main job, so that gamma 0.99 per decision
# looks 8 s ahead (a corner and the climb after it). A lever for the moonshot
# (docs/WALL_PULSE.md). Train with --scenario wall-pulse.
base: sac.yaml
default:
  action_repeat: 4       # a decision per 4 control steps (12.5 Hz), held for 0.08 s
  gamma: 0.99            # per decision: an 8 s horizon (100 decisions)
  buffer_size: 1000000   # transitions kept [decisions]: ~22 min of this run's data
  gradient_steps: 2      # two gradient steps per 8 decisions: update ratio 1/4
  rsi_prob: 0.8          # 80 % of the training resets start within 2 s before a turn ...
  rsi_start: corner      # ... of > 45 deg (the pulse's corners); evaluation: the path's start
  rsi_yaw_jitter: 0.5    # half-width of the drawn starts' heading offset [rad]
  train_env:
    reward:
      tracking_scale: 0.05   # the env's default reach of the tracking term [m]
      progress: 5000.0       # weight of the trajectory fraction p_ref advanced this step
      alignment: 0.5         # weight of -|segment heading - yaw| / (pi/2), every step
