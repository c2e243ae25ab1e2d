"""The shipped controller gains.

The wall gains were found by ``python -m train tune-pid`` on the first (ideal) world; the floor
gains and the switches below were retuned by hand for the calibrated world (``fidelity``,
docs/REPRODUCTION.md): with 0.1-0.3 mm motion-capture noise the robot can follow p_ref 4.5 mm
behind (the paper's regime) instead of 2 cm, if its heading follows the path's line of sight
(``los_distance = 0``: a 4 cm look-ahead on the segment, which is stable where the bearing of a
point 3 mm away is not) and the lag control brakes a catch-up in time (``lag_lead``). The LOS
has a cross-track integral (``los_ki``): with a P heading loop, a servo gain mismatch or a crab
angle needs a standing aim angle, which plain LOS holds as a standing offset of ``los_lookahead``
times it, and p_ref 3 mm ahead turns every 0.1 mm of that offset into 0.03 rad of heading error.
``los_lookahead`` and ``los_ki`` were chosen on seeds 5-14 of both paper presets (seeds 0-4 are
the reported ones). Re-tune after changing the model: ``python -m train tune-pid --write``
rewrites this file; then re-run ``python -m train calibrate``, whose fit depends on the
controller.
"""

from baselines.gains import ControllerConfig, LoopGains

TUNED = ControllerConfig(
    heading_limit=0.8,
    hold_radius=0.002,
    speed_filter_tau=0.03,
    lag_gain=3.0,
    lag_lead=0.2,
    floor_gains=LoopGains(
        heading_kp=4.0, heading_ki=0.0, heading_kd=0.05,
        velocity_kp=2.0, velocity_ki=10.0, lag_set=0.0045,
        los_distance=0.0, los_lookahead=0.04, los_ki=0.3,
    ),
    wall_gains=LoopGains(
        heading_kp=0.5, heading_ki=0.0, heading_kd=0.05,
        velocity_kp=2.0, velocity_ki=10.0, lag_set=0.05,
        los_distance=0.0, los_lookahead=0.1,
    ),
)
