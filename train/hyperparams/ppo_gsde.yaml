# ppo_no_corner.yaml (the main job's recipe until 2026-12-24: no starts before the turns) with
# state-dependent exploration (gSDE, SB3's use_sde): the noise is a linear function of the
# policy's last hidden layer, its weights redrawn every 4th decision, instead of independent
# noise on every decision. gSDE's log_std is per weight of that 64-wide layer: -2.4 (0.09
# each) gives an action noise of std ~0.35 at the start, as ppo.yaml's 0.37 (measured on the
# mix's first observations: -3.0 gives 0.19). A lever (docs/LEVERS.md).
base: ppo_no_corner.yaml
default:
  use_sde: true
  sde_sample_freq: 4     # redraw the exploration weights every 4 decisions (0.32 s)
  log_std_init: -2.4
