# The main job's recipe (ppo.yaml) with two fine-scaled inputs: asinh(cross-track / 0.5 mm) and
# asinh(sin(heading to the segment) / 5 mrad) after the env's 28 entries (train.memory). With
# VecNormalize alone the cross-track entry is scaled by its spread over training (~3 cm), so a
# 0.3 mm offset is 1 % of a unit of input. A lever (docs/LEVERS.md).
base: ppo.yaml
default:
  fine_cross_track_m: 0.0005   # asinh(ct / 0.5 mm): linear within +-0.5 mm, logarithmic beyond
  fine_heading_rad: 0.005      # asinh(sin / 5 mrad): linear within +-0.3 deg
