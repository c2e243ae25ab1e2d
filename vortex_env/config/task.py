"""Time steps, the tether, the task and the reward weights.

Part of :mod:`vortex_env.config`; SI units, validated in ``__post_init__``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

from vortex_env.validation import check_int, check_range

#: standard gravity [m/s^2]
G = 9.81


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
    alignment: float = 0.0  # weight of -|p_ref's segment heading - yaw| / (pi/2), direction-
    # filtered, on every step: pays for each radian turned towards a new segment (a shaping
    # term for the turns of wall-pulse, docs/TRAINING.md; 0: off)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check_range(f"reward.{f.name}", getattr(self, f.name), 0, 1e4)
        check_range("reward.tracking_scale", self.tracking_scale, 0, 10, lo_open=True)
        check_range("reward.cross_track_scale", self.cross_track_scale, 0, 10, lo_open=True)
