# A tiny sweep (the test's): the PID on two shortened scenarios x 2 seeds, and one 256-step PPO
# trial evaluated on one scenario x 1 seed. About 20 s on 2 cores.
#   python -m train sweep --grid tiny --out runs/sweeps/tiny
name: tiny
description: PID on 2 short scenarios x 2 seeds; a 256-step PPO trial on 1 x 1
scenarios:                         # NAME, or NAME: {ScenarioConfig field: value, ...}
  - paper-sawtooth-ceiling: {area_length: 0.2}
  - paper-pulse-floor: {area_length: 0.3, area_width: 0.3}
seeds: [0, 1]
algorithms:
  - pid
  - algo: ppo
    train:
      timesteps: 256
      seeds: [0]
      scenarios: [paper-sawtooth-ceiling]
      env_kwargs: {area_length: 0.2}
      n_envs: 1
      eval_freq: 0
      checkpoint_freq: 0
      hyperparams: {n_steps: 128, batch_size: 64, n_epochs: 1, net_arch: [16, 16]}
    evaluate:                      # this entry's own evaluation cells
      scenarios:
        - paper-sawtooth-ceiling: {area_length: 0.2}
      seeds: [0]
