"""The robot's sensors: noise, latency, vibration, the tether's load cell.

Part of :mod:`vortex_env.config`; SI units, validated in ``__post_init__``.
"""

from __future__ import annotations

from dataclasses import dataclass

from vortex_env.validation import check_range


@dataclass(frozen=True)
class SensorConfig:
    """The robot's sensors (SPEC §1); every draw comes from the env's one seeded generator.

    White noise on every reading; the motion capture's latency; the vibration the EDF induces in
    the IMU, the gyro and the load cells (a unit-variance Ornstein-Uhlenbeck process per signal,
    of correlation time ``vibration_tau``, scaled by the throttle: the fan's speed); and the
    tether's load cell (noise and a per-episode bias per body axis). ``noise=False`` (a scenario
    field) switches every random error off; the latency stays.
    """

    position_sigma: float = 0.0003  # motion-capture position noise, per axis [m] (identified
    # on Fig. 7's heading error; optical systems: 0.05-0.5 mm)
    yaw_sigma: float = 0.001  # motion-capture yaw noise [rad] (assumed: 0.1 mm on markers
    # 0.15 m apart gives sqrt(2) 0.1 / 150 ~ 1 mrad)
    # from the robot's pose to the controller's reading (camera exposure, processing and the
    # radio link); fractional control periods are interpolated linearly
    mocap_latency: float = 0.02  # motion-capture latency [s] (assumed: a camera system's
    # ~10 ms and the radio link's; not identifiable from the paper: train/calibrate.py)
    gyro_sigma: float = 0.005  # yaw-rate gyro noise [rad/s] (assumed)
    imu_sigma: float = 0.002  # IMU roll/pitch noise [rad] (assumed)
    load_cell_sigma: float = 0.4  # load-cell force noise [N] (assumed, Fig. 7's +-1 N band)
    vibration_tau: float = 0.02  # correlation time of the EDF-induced vibration [s] (assumed)
    imu_vibration: float = 0.01  # IMU roll/pitch vibration at full throttle, std [rad]
    # (identified on Fig. 7's e_F band, which F_ref's deviations dominate)
    gyro_vibration: float = 0.05  # gyro vibration at full throttle, std [rad/s] (assumed)
    load_cell_vibration: float = 0.5  # load-cell vibration at full throttle, std [N] (assumed:
    # of the order of the white noise)
    tether_sigma: float = 0.05  # tether load-cell noise per body axis, std [N] (assumed: a
    # 5 kg S-beam cell with a 24-bit amplifier, ~0.1 % of full scale)
    tether_bias: float = 0.2  # tether load-cell bias per body axis: U(-x, x) per episode [N]
    # (assumed: the zero drift of such a cell between tares)

    def __post_init__(self) -> None:
        # motion capture, gyro, IMU: [m], [rad], [rad/s]; forces: [N]
        for name in ("position_sigma", "yaw_sigma", "gyro_sigma", "imu_sigma", "imu_vibration",
                     "gyro_vibration"):
            check_range(f"sensors.{name}", getattr(self, name), 0, 1)
        for name in ("load_cell_sigma", "load_cell_vibration", "tether_sigma", "tether_bias"):
            check_range(f"sensors.{name}", getattr(self, name), 0, 10)
        check_range("sensors.mocap_latency", self.mocap_latency, 0, 0.5)
        check_range("sensors.vibration_tau", self.vibration_tau, 1e-3, 10)

    @property
    def vibrates(self) -> bool:
        """True when any vibration amplitude is positive."""
        return bool(self.imu_vibration or self.gyro_vibration or self.load_cell_vibration)
