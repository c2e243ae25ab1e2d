"""The one validated configuration of the simulator.

Every physical parameter lives here, in SI units, with its unit in the field comment and the
source (``paper`` or ``assumed``, see ``SPEC.md`` §1). Each dataclass is frozen and checks its
fields in ``__post_init__``: a bad value is a :class:`ValueError` that names the field, the value
and the allowed range. ``from_dict`` builds a config from plain data (YAML/JSON) and rejects an
unknown key, suggesting the nearest valid name.

This module imports neither gymnasium nor pymunk.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vortex_env.config.adhesion import AdhesionControlConfig, EDFConfig
from vortex_env.config.robot import ContactConfig, CurvatureConfig, RobotConfig, ServoConfig
from vortex_env.config.sensors import SensorConfig
from vortex_env.config.task import G, RewardConfig, SimConfig, TaskConfig, TetherConfig
from vortex_env.validation import (  # noqa: F401  (re-exported: importable from here)
    check_choice,
    check_int,
    check_range,
    from_dict,
    load_file,
    replace,
    unknown_key_error,
)

__all__ = [
    "G", "PhysicsConfig", "RobotConfig", "ServoConfig", "ContactConfig", "CurvatureConfig",
    "EDFConfig", "AdhesionControlConfig", "SensorConfig", "SimConfig", "TetherConfig",
    "TaskConfig", "RewardConfig", "IDEAL_VALUES", "check_choice", "check_int", "check_range",
    "from_dict", "load_file", "replace", "unknown_key_error",
]


#: the ideal world's values of the parameters the calibration identified (``PhysicsConfig.ideal``):
#: motion capture 0.5 mm / 2 mrad, fan time constant 0.1 s, adhesion PI with feed-forward
IDEAL_VALUES: dict[str, dict[str, Any]] = {
    "sensors": {"position_sigma": 0.0005, "yaw_sigma": 0.002},
    "edf": {"tau": 0.10},
    "adhesion_control": {"feedforward": True},
}


@dataclass(frozen=True)
class PhysicsConfig:
    """Everything the physics layer needs: robot, fan, adhesion PI, sensors, steps, tether
    (and the curved-surface model, ``curvature``)."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    curvature: CurvatureConfig = field(default_factory=CurvatureConfig)
    edf: EDFConfig = field(default_factory=EDFConfig)
    adhesion_control: AdhesionControlConfig = field(default_factory=AdhesionControlConfig)
    sensors: SensorConfig = field(default_factory=SensorConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    tether: TetherConfig = field(default_factory=TetherConfig)
    servo: ServoConfig = field(default_factory=ServoConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value, kind = getattr(self, f.name), f.default_factory
            if not isinstance(value, kind):
                raise ValueError(f"physics.{f.name}={value!r:.60} must be a {kind.__name__} "
                                 "(or a mapping of its fields)")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None) -> PhysicsConfig:
        """Build from nested plain data; unknown keys raise with a suggestion."""
        return from_dict(cls, data)

    def ideal(self) -> PhysicsConfig:
        """The ideal world (``fidelity="ideal"``): this config with every non-ideality off and
        the calibrated parameters at their ideal values.

        Off: the motion capture's latency, the EDF's vibration (IMU, gyro, load cells) and thrust
        ripple, the tether load cell's noise and bias (the observation then has the true pull),
        the spin-up hold, the servos' quantisation, dead band, gain mismatch and torque limit,
        lateral creep, the friction field and inertial load transfer. Set to the ideal
        values (:data:`IDEAL_VALUES`): the motion capture's white noise, the fan's time constant
        and the adhesion PI's feed-forward. Every other field is kept as configured.
        ``CHANGELOG.md`` says which results and models were made in this world.
        """
        sensors = replace(self.sensors, mocap_latency=0.0, imu_vibration=0.0,
                          gyro_vibration=0.0, load_cell_vibration=0.0, tether_sigma=0.0,
                          tether_bias=0.0, **IDEAL_VALUES["sensors"])
        return replace(
            self,
            robot=replace(self.robot, inertial_load_transfer=False),
            edf=replace(self.edf, ripple=0.0, spinup_hold=0.0, **IDEAL_VALUES["edf"]),
            adhesion_control=replace(self.adhesion_control,
                                     **IDEAL_VALUES["adhesion_control"]),
            sensors=sensors, servo=ServoConfig.off(), contact=ContactConfig.off())

    @classmethod
    def from_file(cls, path: str | Path) -> PhysicsConfig:
        """Build from a YAML or JSON file of nested plain data, validated like ``from_dict``."""
        return from_dict(cls, load_file(path))
