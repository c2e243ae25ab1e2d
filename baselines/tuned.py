"""The shipped controller gains, found by ``python -m train.tune_pid``.

Re-tune after changing the model: ``python -m train.tune_pid --write`` rewrites this file.
"""

from baselines.gains import ControllerConfig, LoopGains

TUNED = ControllerConfig(
    heading_limit=0.8,
    floor_gains=LoopGains(
        heading_kp=4.0, heading_ki=0.0, heading_kd=0.05,
        velocity_kp=2.0, velocity_ki=10.0, lag_set=0.02,
        los_distance=0.06, los_lookahead=0.05,
    ),
    wall_gains=LoopGains(
        heading_kp=0.5, heading_ki=0.0, heading_kd=0.05,
        velocity_kp=2.0, velocity_ki=10.0, lag_set=0.05,
        los_distance=0.0, los_lookahead=0.1,
    ),
)
