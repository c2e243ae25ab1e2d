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
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vortex_env.validation import (  # noqa: F401  (re-exported: importable from here)
    check_choice,
    check_int,
    check_range,
    from_dict,
    load_file,
    replace,
    unknown_key_error,
)

#: standard gravity [m/s^2]
G = 9.81


@dataclass(frozen=True)
class RobotConfig:
    """The skid-steer robot body, wheels and servos (SPEC §1)."""

    mass: float = 2.21  # total mass m with sensors [kg] (paper)
    edf_mass: float = 0.40  # EDF assembly mass on the load cells m' [kg] (assumed)
    length: float = 0.25  # body length L [m] (assumed)
    width: float = 0.22  # body width W [m] (assumed)
    wheel_a: float = 0.09  # wheel x offset a: wheels at x = +-a [m] (assumed)
    wheel_b: float = 0.10  # half track b: wheels at y = +-b [m] (assumed)
    wheel_radius: float = 0.030  # wheel radius r [m] (assumed)
    wheel_mass: float = 0.10  # mass of each wheel + servo, part of ``mass`` [kg] (assumed)
    com_height: float = 0.04  # centre-of-mass height h above the surface [m] (assumed)
    mu_static: float = 0.6  # wheel-surface static friction coefficient [-] (assumed)
    mu_kinetic: float = 0.5  # wheel-surface sliding friction coefficient [-] (assumed)
    max_wheel_speed: float = 0.18  # wheel ground speed at the servo's 57 rpm [m/s] (assumed)
    servo_tau: float = 0.03  # servo speed response time constant [s] (assumed)
    stick_speed: float = 1e-3  # slip speed below which a wheel counts as sticking [m/s] (assumed)
    # the d'Alembert force -m a of the chassis' acceleration at the CM height moves load between
    # the wheels like any in-plane force (peaks of ~2 m/s^2 move ~14 % of a wheel's load)
    inertial_load_transfer: bool = True
    pitch_tau: float = 0.02  # lag of that load shift: the chassis rocking on its tyres [s]

    def __post_init__(self) -> None:
        check_range("robot.mass", self.mass, 0, lo_open=True)
        check_range("robot.edf_mass", self.edf_mass, 0, self.mass, hi_open=True)
        check_range("robot.length", self.length, 0, lo_open=True)
        check_range("robot.width", self.width, 0, lo_open=True)
        check_range("robot.wheel_a", self.wheel_a, 0, self.length / 2, lo_open=True)
        check_range("robot.wheel_b", self.wheel_b, 0, self.width / 2, lo_open=True)
        check_range("robot.wheel_radius", self.wheel_radius, 0, lo_open=True)
        check_range("robot.wheel_mass", self.wheel_mass, 0, self.mass / 8, lo_open=True)
        if self.inertia <= 4 * self.wheel_mass * (self.wheel_a**2 + self.wheel_b**2):
            raise ValueError(
                f"robot.wheel_mass={self.wheel_mass!r} is too large: the wheels' yaw inertia "
                f"exceeds the body's; allowed below "
                f"{self.inertia / (4 * (self.wheel_a**2 + self.wheel_b**2)):.4g} kg"
            )
        check_range("robot.com_height", self.com_height, 0)
        check_range("robot.mu_static", self.mu_static, 0, 5, lo_open=True)
        check_range("robot.mu_kinetic", self.mu_kinetic, 0, self.mu_static, lo_open=True)
        check_range("robot.max_wheel_speed", self.max_wheel_speed, 0, 10, lo_open=True)
        check_range("robot.servo_tau", self.servo_tau, 0, 10)
        check_range("robot.stick_speed", self.stick_speed, 0, 1, lo_open=True)
        check_range("robot.pitch_tau", self.pitch_tau, 1e-4, 1.0)
        if not isinstance(self.inertial_load_transfer, bool):
            raise ValueError(f"robot.inertial_load_transfer={self.inertial_load_transfer!r} "
                             "must be true or false")

    @property
    def half_diagonal(self) -> float:
        """Half the body's diagonal [m]: the radius obstacles are inflated by."""
        return 0.5 * math.hypot(self.length, self.width)

    @property
    def inertia(self) -> float:
        """Yaw moment of inertia of the body as a uniform box [kg m^2]."""
        return self.mass * (self.length**2 + self.width**2) / 12.0


@dataclass(frozen=True)
class EDFConfig:
    """The electric ducted fan: throttle to adhesion force (SPEC §1), its ripple and start-up."""

    f_max: float = 70.0  # adhesion force at full throttle [N] (assumed; 64 % gives ~36 N)
    exponent: float = 1.5  # steady state F = f_max * T**exponent [-] (assumed)
    tau: float = 0.125  # first-order time constant of the force [s] (identified on Fig. 7's
    # first throttle peak: ``python -m train calibrate``)
    delay: float = 0.03  # transport delay from throttle to force [s] (assumed)
    power_max: float = 350.0  # electrical power at full throttle [W] (assumed, for energy_J)
    # momentum theory: the induced power of a fan making thrust F is ~ F**1.5, so the electrical
    # power is power_max (F / f_max)**power_exponent = power_max T**(exponent power_exponent)
    power_exponent: float = 1.5  # [-] (momentum theory)
    # thrust ripple: the force is multiplied by (1 + ripple r), r a unit-variance
    # Ornstein-Uhlenbeck process of correlation time ripple_tau (turbulence in the skirt gap)
    ripple: float = 0.005  # relative standard deviation of the thrust ripple [-] (assumed:
    # 0.18 N at 36 N)
    ripple_tau: float = 0.05  # correlation time of the ripple [s] (assumed)
    # start-up as in the paper's experiments: the fan starts at rest and the onboard adhesion
    # PI spins it up while the robot is held in place; the path starts when it is released
    spinup_hold: float = 1.5  # time the robot is held while the fan spins up [s] (assumed: the
    # PI settles in < 1 s); 0: start at the steady state of F_ref (spun up before the episode)

    def __post_init__(self) -> None:
        check_range("edf.f_max", self.f_max, 0, lo_open=True)
        check_range("edf.exponent", self.exponent, 0.1, 5)
        check_range("edf.tau", self.tau, 0, 10)
        check_range("edf.delay", self.delay, 0, 1)
        check_range("edf.power_max", self.power_max, 0)
        check_range("edf.power_exponent", self.power_exponent, 0.5, 3)
        check_range("edf.ripple", self.ripple, 0, 0.5)
        check_range("edf.ripple_tau", self.ripple_tau, 1e-3, 10)
        check_range("edf.spinup_hold", self.spinup_hold, 0, 30)


@dataclass(frozen=True)
class AdhesionControlConfig:
    """The onboard adhesion PI of SPEC §2 (e_F = F_VA - F_ref to throttle).

    The compensator gain K of F_ref = F_c (K + 1) is a scenario field (``ScenarioConfig.k_comp``,
    ``gymnasium.make(..., k_comp=...)``), since it is chosen per surface and tether.
    """

    kp: float = 0.004  # proportional gain [1/N] (assumed, tuned)
    ki: float = 0.08  # integral gain [1/(N s)] (assumed, tuned)
    # add the steady-state throttle of F_ref to the PI output (an addition to the paper's loop,
    # Fig. 4, which is a PI alone: the calibrated world uses the paper's loop)
    feedforward: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.feedforward, bool):
            raise ValueError(f"adhesion_control.feedforward={self.feedforward!r} must be true "
                             "or false")
        check_range("adhesion_control.kp", self.kp, 0, 1)
        check_range("adhesion_control.ki", self.ki, 0, 10)


@dataclass(frozen=True)
class SensorConfig:
    """The robot's sensors (SPEC §1); every draw comes from the env's one seeded generator.

    White noise on every reading; the motion capture's latency; the vibration the EDF induces in
    the IMU, the gyro and the load cells (a unit-variance Ornstein-Uhlenbeck process per signal,
    of correlation time ``vibration_tau``, scaled by the throttle: the fan's speed); and the
    tether's load cell (noise and a per-episode bias per body axis). ``noise=False`` (a scenario
    field) switches every random error off; the latency stays.
    """

    position_sigma: float = 0.0002  # motion-capture position noise, per axis [m] (identified
    # on Fig. 7's tracking and heading errors; optical systems: 0.05-0.5 mm)
    yaw_sigma: float = 0.001  # motion-capture yaw noise [rad] (assumed: 0.1 mm on markers
    # 0.15 m apart gives sqrt(2) 0.1 / 150 ~ 1 mrad)
    # from the robot's pose to the controller's reading (camera exposure, processing and the
    # radio link); fractional control periods are interpolated linearly
    mocap_latency: float = 0.02  # motion-capture latency [s] (identified on Fig. 7; camera
    # systems 5-20 ms, plus the radio link)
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
        for name in ("position_sigma", "yaw_sigma", "gyro_sigma", "imu_sigma",
                     "load_cell_sigma", "imu_vibration", "gyro_vibration",
                     "load_cell_vibration", "tether_sigma", "tether_bias"):
            check_range(f"sensors.{name}", getattr(self, name), 0, 1 if "sigma" in name
                        and "load_cell" not in name and "tether" not in name else 10)
        check_range("sensors.mocap_latency", self.mocap_latency, 0, 0.5)
        check_range("sensors.vibration_tau", self.vibration_tau, 1e-3, 10)

    @property
    def vibrates(self) -> bool:
        """True when any vibration amplitude is positive."""
        return bool(self.imu_vibration or self.gyro_vibration or self.load_cell_vibration)


@dataclass(frozen=True)
class ServoConfig:
    """The wheel servos' imperfections beyond their first-order lag (``robot.servo_tau``).

    Per wheel: the side's command is quantised to the servo's speed resolution and zeroed
    inside a dead band, multiplied by the wheel's own gain (radius tolerance and calibration:
    ``U(1 - gain_mismatch, 1 + gain_mismatch)`` per wheel and episode), and limited by the
    torque-speed line of the motor, ``|v| <= no_load_speed (1 - torque / stall_torque)``, with
    the torque the wheel's friction force times its radius in the last physics step.
    """

    # XL430-class servo: 0.229 rev/min per unit at r = 0.03 m: 0.229 * 2 pi / 60 * 0.03
    speed_quantum: float = 0.00072  # speed resolution of the command [m/s] (XL430 class:
    # 0.229 rev/min per unit at r = 0.03 m); 0: continuous
    dead_band: float = 0.00072  # |command| below this gives no motion [m/s] (assumed: one unit)
    gain_mismatch: float = 0.02  # per-wheel gain half-width [-] (assumed: +-0.6 mm on the
    # 30 mm wheel radius and the servos' calibration)
    stall_torque: float = 1.4  # motor stall torque [N m] (XL430-W250 class at 11.1 V); inf: no
    # torque-speed limit
    no_load_speed: float = 0.192  # wheel ground speed with no load [m/s] (61 rev/min at r)

    def __post_init__(self) -> None:
        check_range("servo.speed_quantum", self.speed_quantum, 0, 0.1)
        check_range("servo.dead_band", self.dead_band, 0, 0.1)
        check_range("servo.gain_mismatch", self.gain_mismatch, 0, 0.5)
        if self.stall_torque != math.inf:
            check_range("servo.stall_torque", self.stall_torque, 0, 1e3, lo_open=True)
        check_range("servo.no_load_speed", self.no_load_speed, 0, 10, lo_open=True)

    @classmethod
    def off(cls) -> ServoConfig:
        """Ideal servos: continuous commands, equal gains, no torque limit."""
        return cls(speed_quantum=0.0, dead_band=0.0, gain_mismatch=0.0, stall_torque=math.inf)


@dataclass(frozen=True)
class ContactConfig:
    """Wheel-surface contact beyond Coulomb's law: lateral creep and friction over the panel.

    *Creep*: a rolling wheel under a side load F_y drifts sideways at the slip angle
    ``F_y / (cornering_stiffness N)`` (the linear range of a tyre's side force), so a robot
    driving across a wall at speed v crabs down-slope at ``v m g / (cornering_stiffness N)``;
    a wheel at rest does not creep. *Friction field*: mu_s and mu_k are multiplied by
    ``1 + mu_variation f(x, y)``, f a seeded, smooth, unit-variance random field (a sum of
    ``MU_FIELD_MODES`` plane waves of wavelength ``mu_length``), drawn per episode.
    """

    cornering_stiffness: float = 20.0  # side force per load per rad of slip [1/rad] (assumed:
    # small solid rubber wheels, stiffer for their load than car tyres at 10-20); inf: no creep
    mu_variation: float = 0.03  # relative std of mu over the panel [-] (assumed)
    mu_length: float = 0.2  # wavelength of the friction field [m] (assumed)

    def __post_init__(self) -> None:
        if self.cornering_stiffness != math.inf:
            check_range("contact.cornering_stiffness", self.cornering_stiffness, 0, 1e4,
                        lo_open=True)
        check_range("contact.mu_variation", self.mu_variation, 0, 0.3)
        check_range("contact.mu_length", self.mu_length, 0.01, 100)

    @classmethod
    def off(cls) -> ContactConfig:
        """Pure Coulomb contact with one mu everywhere."""
        return cls(cornering_stiffness=math.inf, mu_variation=0.0)


@dataclass(frozen=True)
class SimConfig:
    """Time steps and solver settings."""

    control_dt: float = 0.02  # control period T_s [s] (assumed)
    physics_dt: float = 0.005  # physics step; must divide control_dt [s] (assumed, <= 0.005)
    solver_iterations: int = 10  # pymunk solver iterations per physics step [-]
    # iterations of the first control step after a reset, when the solver has no warm start:
    # at solver_iterations it leaves the resting wheels a little slip, they break into sliding
    # friction, and a robot held at 1.0-1.15 F_c on a wall slides off [-]
    start_iterations: int = 100
    gravity: float = G  # gravitational acceleration [m/s^2]

    def __post_init__(self) -> None:
        check_range("sim.control_dt", self.control_dt, 0.001, 1.0)
        check_range("sim.physics_dt", self.physics_dt, 1e-5, 0.005)
        ratio = self.control_dt / self.physics_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(
                f"sim.physics_dt={self.physics_dt!r} must divide sim.control_dt="
                f"{self.control_dt!r} a whole number of times"
            )
        check_int("sim.solver_iterations", self.solver_iterations, 1, 200)
        check_int("sim.start_iterations", self.start_iterations, 1, 1000)
        check_range("sim.gravity", self.gravity, 0.1, 100)  # g = 0: F_ref = 0, nothing holds

    @property
    def substeps(self) -> int:
        """Physics steps per control step [-]."""
        return int(round(self.control_dt / self.physics_dt))


@dataclass(frozen=True)
class TetherConfig:
    """The power tether (SPEC §4). Positions are surface coordinates [m]."""

    anchor: tuple[float, float] | None = None  # fixed anchor [m]; None: above the scan area's top
    anchor_margin: float = 0.5  # with anchor=None: distance above the area's top edge [m]
    length: float | None = None  # cable length [m]; None: anchor-to-farthest-waypoint + slack
    slack: float = 0.5  # with length=None: extra length beyond the farthest waypoint [m]
    mass_per_length: float = 0.06  # cable weight per length [kg/m] (assumed)
    friction: float = 0.4  # cable-surface friction coefficient [-] (assumed)
    drag_speed: float = 0.01  # speed at which cable drag reaches its Coulomb level [m/s]
    # lumped model, taut: 5 kN/m (a power cable of EA ~ 1e4 N over ~2 m) stretches 2.6 mm under
    # the robot's largest floor traction mu_s m g = 13 N; explicit, stable while k < 4 m / dt^2
    stiffness: float = 5000.0  # spring rate when taut [N/m] (assumed)
    damping: float = 100.0  # damping when taut [N s/m] (assumed; ~0.5 of critical with the robot)
    attach_x: float = -0.10  # attachment point on the robot, body x [m] (assumed: rear); the
    # cable pulls parallel to the surface, and for the wheels' load transfer its pull acts at
    # the CM height, as gravity's in-plane part does (attachment height = CM height, assumed)
    ceiling_sag: float = 0.3  # on a ceiling: cable length hanging off the robot [m] (assumed)
    twist_limit: float = 2 * math.pi  # |accumulated net yaw| that ends the episode [rad]
    overstretch: float = 0.05  # extension beyond the length that ends the episode [m]
    chain_links: int = 24  # links of the chain model [-]
    chain_radius: float = 0.005  # chain model: link collision radius = cable radius [m] (assumed)

    def __post_init__(self) -> None:
        if self.anchor is not None:
            if isinstance(self.anchor, (str, bytes, Mapping)) or not hasattr(self.anchor,
                                                                            "__len__") \
                    or len(self.anchor) != 2:
                raise ValueError(f"tether.anchor={self.anchor!r} must be an (x, y) pair [m]")
            for v in self.anchor:
                check_range("tether.anchor entry", v, -1e4, 1e4)  # [m]
            object.__setattr__(self, "anchor", tuple(float(v) for v in self.anchor))
        check_range("tether.anchor_margin", self.anchor_margin, 0, 100)
        if self.length is not None:
            check_range("tether.length", self.length, 0, 1000, lo_open=True)
        check_range("tether.slack", self.slack, 0, 100)
        check_range("tether.mass_per_length", self.mass_per_length, 0, 10)
        check_range("tether.friction", self.friction, 0, 5)
        check_range("tether.drag_speed", self.drag_speed, 0, 1, lo_open=True)
        check_range("tether.stiffness", self.stiffness, 0, 1e5, lo_open=True)
        check_range("tether.damping", self.damping, 0, 1e3)
        check_range("tether.attach_x", self.attach_x, -1, 1)
        check_range("tether.ceiling_sag", self.ceiling_sag, 0, 10)
        check_range("tether.twist_limit", self.twist_limit, 0, 1e3, lo_open=True)
        check_range("tether.overstretch", self.overstretch, 0, 10, lo_open=True)
        check_int("tether.chain_links", self.chain_links, 20, 200)
        check_range("tether.chain_radius", self.chain_radius, 0, 0.1)


@dataclass(frozen=True)
class TaskConfig:
    """How the env follows the trajectory and ends episodes."""

    lookahead_steps: tuple[int, ...] = (25, 50, 100)  # extra reference points ahead [steps]
    reach_radius: float = 0.02  # "progress" mode: p_ref advances once the robot is this close [m]
    max_advance: int = 5  # "progress" mode: most trajectory points p_ref advances per step [-]
    finish_radius: float = 0.03  # completed: last point reached and robot this close to it [m]
    lost_distance: float = 0.30  # tracking error that ends the episode ("lost_path") [m]
    panel_margin: float = 0.60  # panel edge beyond the path's bounding box ("off_surface") [m]
    coverage_cell: float = 0.01  # along-line resolution of the coverage bookkeeping [m]
    obs_position_range: float = 1.0  # bound of relative positions in the observation [m]

    def __post_init__(self) -> None:
        if not 1 <= len(self.lookahead_steps) <= 3:  # the observation has 3 look-ahead points
            raise ValueError(f"task.lookahead_steps={self.lookahead_steps!r} must hold 1 to 3 "
                             "step counts")
        for k in self.lookahead_steps:
            check_int("task.lookahead_steps[]", k, 1, 100_000)
        check_range("task.reach_radius", self.reach_radius, 0, 1, lo_open=True)
        check_int("task.max_advance", self.max_advance, 1, 100)
        check_range("task.finish_radius", self.finish_radius, 0, 1, lo_open=True)
        check_range("task.lost_distance", self.lost_distance, 0.01, 10)
        check_range("task.panel_margin", self.panel_margin, 0.1, 100)
        check_range("task.coverage_cell", self.coverage_cell, 1e-4, 1)
        check_range("task.obs_position_range", self.obs_position_range, 0.1, 100)


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the named reward terms; the reward is their weighted sum (see the env docs)."""

    tracking: float = 1.0  # weight of 1 - min(tracking_error / tracking_scale, 1) per step
    tracking_scale: float = 0.05  # tracking error at which the tracking term reaches 0 [m]
    heading: float = 0.3  # weight of -|e_delta| / (pi/2) on scan segments
    cross_track: float = 0.5  # weight of -min(cross_track_error / cross_track_scale, 1) on scan
    cross_track_scale: float = 0.01  # cross-track error at which that term reaches -1 [m]
    coverage: float = 20.0  # weight of the coverage gained this step (0-1 over the episode)
    progress: float = 5.0  # weight of the trajectory fraction p_ref advanced this step
    effort: float = 0.01  # weight of -mean(action^2)
    smoothness: float = 0.05  # weight of -mean((action - previous action)^2)
    energy: float = 0.02  # weight of -(EDF power / max power) per step
    terminal: float = 50.0  # weight of the -1 paid on detached / off_surface / lost_path / ...
    completion: float = 20.0  # weight of the +1 paid when the path is completed

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check_range(f"reward.{f.name}", getattr(self, f.name), 0, 1e4)
        check_range("reward.tracking_scale", self.tracking_scale, 0, 10, lo_open=True)
        check_range("reward.cross_track_scale", self.cross_track_scale, 0, 10, lo_open=True)


#: the first model's values of the parameters the calibration changed (``PhysicsConfig.ideal``):
#: motion capture 0.5 mm / 2 mrad, fan time constant 0.1 s, adhesion PI with feed-forward
IDEAL_VALUES: dict[str, dict[str, Any]] = {
    "sensors": {"position_sigma": 0.0005, "yaw_sigma": 0.002},
    "edf": {"tau": 0.10},
    "adhesion_control": {"feedforward": True},
}


@dataclass(frozen=True)
class CurvatureConfig:
    """The curved-surface model (``vortex_env/physics/curved.py``): chassis warp and skirt gap.

    Used only on a cylinder (``surface="cylinder"``); a flat panel never reads them.
    """

    # radial stiffness of one wheel's tyre: decides when a rigid chassis rests on three wheels
    # on a cylinder (the fourth lifts below R = 2 k a b |sin 2psi| / N: 9 m at 45 deg, 40 N)
    wheel_stiffness: float = 2.0e4  # [N/m] (assumed: a 60 mm rubber-tyred wheel, 20 N/mm)
    skirt_gap: float = 0.010  # nominal skirt-to-surface gap on a flat panel g_0 [m] (assumed)
    skirt_half_width: float = 0.10  # skirt half-width w_s across the axis [m] (assumed: = b)

    def __post_init__(self) -> None:
        check_range("curvature.wheel_stiffness", self.wheel_stiffness, 0, 1e8, lo_open=True)
        check_range("curvature.skirt_gap", self.skirt_gap, 0, 0.1, lo_open=True)
        check_range("curvature.skirt_half_width", self.skirt_half_width, 0, 1, lo_open=True)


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
        """The world before the fidelity model (``fidelity="ideal"``): this config with every
        non-ideality off and the calibrated parameters at their first values.

        Off: the motion capture's latency, the EDF's vibration (IMU, gyro, load cells) and thrust
        ripple, the tether load cell's noise and bias (the observation then has the true pull),
        the spin-up hold, the servos' quantisation, dead band, gain mismatch and torque limit,
        lateral creep, the friction field and inertial load transfer. Back to the first model's
        values (:data:`IDEAL_VALUES`): the motion capture's white noise, the fan's time constant
        and the adhesion PI's feed-forward. Every other field is kept as configured. Results and
        models from before 2026-12-21 were made in this world.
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
