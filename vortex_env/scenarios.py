"""Scenario presets: the paper's two experiments and the wall cases (docs/SPEC.md §7).

A :class:`ScenarioConfig` says which surface, which coverage path and which task settings an
episode uses. ``SCENARIOS`` maps preset names to configs; every ``gymnasium.make`` keyword of
``docs/API.md`` overrides a field of the chosen preset.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vortex_env.config import check_choice, check_range, from_dict, load_file, unknown_key_error
from vortex_env.physics.tether_base import TETHER_KINDS  # the tether models (one list of them)

PATH_KINDS = ("sawtooth", "pulse")
#: "calibrated": the fidelity model identified on the paper's Fig. 7 (docs/REPRODUCTION.md);
#: "ideal": every non-ideality of it off (``PhysicsConfig.ideal``)
FIDELITY_LEVELS = ("calibrated", "ideal")
ADHESION_MODES = ("auto", "agent")
REFERENCE_MODES = ("time", "progress")


#: smallest sensor swath / line spacing [m] and reference speed [m/s]: below them the path's
#: line count or the trajectory's point count runs into the millions
MIN_ZETA = 0.005
MIN_SPEED = 0.001

#: the surfaces, a cylinder's axis directions and sides, and its radius range [m]: from the
#: model's smallest (``cylinder.MIN_RADIUS``: the robot's body would touch a tighter concave
#: surface) to one that is a flat panel in effect
SURFACE_KINDS = ("flat", "cylinder")
CYLINDER_AXES = ("horizontal", "vertical")  # = physics.cylinder.AXES
CYLINDER_SIDES = ("outside", "inside")  # = physics.curved.SIDES
RADIUS_RANGE = (0.25, 1e6)

@dataclass(frozen=True)
class ScenarioConfig:
    """One experiment: surface, scan area, path parameters and task options."""

    path: str = "sawtooth"  # coverage path kind: "sawtooth" or "pulse"
    # flat panel's inclination alpha [deg]: 0 floor, 90 wall, 180 ceiling; None: 180 on a flat
    # panel; on a cylinder it must not be given (a ValueError: the local inclination follows
    # from area_angle_deg and the position)
    inclination_deg: float | None = None
    area_length: float = 0.6  # scan area length S_L, along the scan lines [m]
    area_width: float = 0.1  # scan area width S_W, across the scan lines [m]
    zeta: float = 0.05  # distance between scan lines [m]
    area_origin: tuple[float, float] = (0.0, 0.0)  # lower-left corner of the scan area [m]
    area_yaw_deg: float = 0.0  # rotation of the scan lines from the surface's horizontal [deg]
    p_offset: float = 0.15  # P_offset, extension before/after each scan segment [m]
    s_offset: float = 0.30  # S_offset, steering extension of the sawtooth [m]
    pause: float = 1.0  # pause T_p at the sawtooth's A', A'', B', B'' points [s]
    v_scan: float = 0.06  # reference speed on scan segments [m/s]
    v_transit: float = 0.06  # reference speed on the other segments [m/s]
    # adhesion disturbance-compensator gain K [-]; None: the paper's 0.66, raised (up to 1) where
    # the sliding margin would hold less than 3 standard deviations of the friction field
    # (near the friction angle, e.g. 0.80 at 45 deg: physics.adhesion.compensator_gain)
    k_comp: float | None = None
    adhesion: str = "auto"  # "auto": onboard PI sets the throttle; "agent": the action does
    tether: str = "lumped"  # tether model: "none", "lumped", "chain"
    reference: str = "time"  # "time": p_ref advances each step; "progress": as the robot reaches it
    randomize: bool = False  # domain randomisation of physical parameters at each reset
    noise: bool = True  # sensor noise on
    obstacles: tuple[Mapping[str, Any], ...] = ()  # obstacle dicts, surface coordinates [m]
    # curved surfaces (vortex_env/physics/cylinder.py): "flat" (the panel above) or "cylinder";
    # on a cylinder the robot drives in the unrolled surface and inclination_deg is not given:
    # the local inclination follows from area_angle_deg and the position
    surface: str = "flat"  # "flat" or "cylinder"
    radius: float = 1.88  # cylinder radius R [m] (cylinder only; 1.88 m: a narrow-body fuselage)
    cylinder_axis: str = "horizontal"  # "horizontal" (fuselage, pipe: x along the axis, y round
    # it, up-slope at the area) or "vertical" (a tank: x round it, y up; a wall everywhere)
    cylinder_side: str = "outside"  # "outside" (convex) or "inside" (concave)
    # circumferential angle of the scan area's centre from the cylinder's top (12 o'clock) [deg],
    # horizontal axis only: outside 0 crown, 90 side, 180 belly; inside 180 - the inclination
    area_angle_deg: float = 90.0
    time_limit_factor: float = 1.5  # episode time limit / trajectory duration [-]
    fidelity: str = "calibrated"  # "calibrated" world or "ideal" (non-idealities off)

    def __post_init__(self) -> None:
        check_choice("path", self.path, PATH_KINDS)
        check_choice("surface", self.surface, SURFACE_KINDS)
        if self.surface == "cylinder":
            if self.inclination_deg is not None:
                raise ValueError(
                    f"inclination_deg={self.inclination_deg!r} cannot be given with "
                    "surface='cylinder': a cylinder's local inclination follows from "
                    "area_angle_deg (0 to 180 deg from its top) and the position; give "
                    "inclination_deg (0 to 180 deg) only with surface='flat'")
        else:
            if self.inclination_deg is None:
                object.__setattr__(self, "inclination_deg", 180.0)  # the ceiling
            check_range("inclination_deg", self.inclination_deg, 0.0, 180.0)
        check_range("area_length", self.area_length, 0.0, 1000.0, lo_open=True)
        check_range("area_width", self.area_width, 0.0, 1000.0, lo_open=True)
        check_range("zeta", self.zeta, MIN_ZETA, self.area_width)
        if isinstance(self.area_origin, (str, bytes)) or not hasattr(self.area_origin, "__len__") \
                or len(self.area_origin) != 2:
            raise ValueError(f"area_origin={self.area_origin!r} must be an (x, y) pair [m]")
        for v in self.area_origin:
            check_range("area_origin", v, -1e4, 1e4)
        object.__setattr__(self, "area_origin", tuple(float(v) for v in self.area_origin))
        check_range("area_yaw_deg", self.area_yaw_deg, -1e6, 1e6)
        check_range("p_offset", self.p_offset, 0.0, 100.0)
        check_range("s_offset", self.s_offset, 0.0, 100.0)
        check_range("pause", self.pause, 0.0, 60.0)
        check_range("v_scan", self.v_scan, MIN_SPEED, 1.0)
        check_range("v_transit", self.v_transit, MIN_SPEED, 1.0)
        if self.k_comp is not None:
            check_range("k_comp", self.k_comp, 0.0, 1.0)
        check_choice("adhesion", self.adhesion, ADHESION_MODES)
        check_choice("tether", self.tether, TETHER_KINDS)
        check_choice("reference", self.reference, REFERENCE_MODES)
        for name in ("randomize", "noise"):
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name}={value!r} must be a bool")
            object.__setattr__(self, name, bool(value))  # numpy's bool stored as Python's
        if isinstance(self.obstacles, (str, bytes)) or not isinstance(self.obstacles, Sequence):
            raise ValueError(f"obstacles={self.obstacles!r} must be a sequence of dicts")
        for ob in self.obstacles:
            if not isinstance(ob, Mapping):
                raise ValueError(f"obstacles entry {ob!r} must be a dict")
        check_range("radius", self.radius, *RADIUS_RANGE)
        check_choice("cylinder_axis", self.cylinder_axis, CYLINDER_AXES)
        check_choice("cylinder_side", self.cylinder_side, CYLINDER_SIDES)
        check_range("area_angle_deg", self.area_angle_deg, 0.0, 180.0)
        check_range("time_limit_factor", self.time_limit_factor, 1.0, 100.0)
        check_choice("fidelity", self.fidelity, FIDELITY_LEVELS)

    @property
    def alpha(self) -> float:
        """Inclination [rad]; on a cylinder: the local inclination at the scan area's centre."""
        if self.surface == "cylinder":
            if self.cylinder_axis == "vertical":
                return math.pi / 2
            angle = math.radians(self.area_angle_deg)
            return angle if self.cylinder_side == "outside" else math.pi - angle
        return math.radians(self.inclination_deg)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ScenarioConfig:
        """Build from plain data; unknown keys raise with a suggestion."""
        data = dict(data)
        for key in ("area_origin",):
            if key in data and isinstance(data[key], list):
                data[key] = tuple(data[key])
        if "obstacles" in data:
            data["obstacles"] = tuple(data["obstacles"] or ())
        return from_dict(cls, data, kind="scenario field")

    @classmethod
    def from_file(cls, path: str | Path) -> ScenarioConfig:
        """Build from a YAML or JSON file; a ``base`` key names a preset the rest overrides."""
        data = load_file(path)
        base = data.pop("base", None)
        if base is not None:
            return resolve_scenario(base, data)
        return cls.from_dict(data)


_SAWTOOTH_PAPER = dict(
    path="sawtooth", area_length=0.6, area_width=0.1, zeta=0.05, p_offset=0.15, s_offset=0.30,
    pause=1.0, v_scan=0.06, v_transit=0.06,
)
_PULSE_PAPER = dict(
    path="pulse", area_length=2.0, area_width=0.9, zeta=0.3, p_offset=0.25, s_offset=0.30,
    pause=0.0, v_scan=0.06, v_transit=0.06,
)

#: preset name -> scenario. The paper's Fig. 7 and Fig. 8 experiments, two wall cases and three
#: curved surfaces (a fuselage's side, a pipe's inside).
SCENARIOS: dict[str, ScenarioConfig] = {
    # Fig. 7: sawtooth on an inverted flat surface (ceiling)
    "paper-sawtooth-ceiling": ScenarioConfig(inclination_deg=180.0, **_SAWTOOTH_PAPER),
    # Fig. 8: pulse on the floor
    "paper-pulse-floor": ScenarioConfig(inclination_deg=0.0, **_PULSE_PAPER),
    # vertical wall, horizontal scan lines: no turns, backward returns (the paper's argument)
    "wall-sawtooth": ScenarioConfig(inclination_deg=90.0, **_SAWTOOTH_PAPER),
    # vertical wall, pulse path: in-place 90 deg turns slide a skid-steer robot (SPEC §6): a
    # challenge for learned policies. Area reduced to 1.0 x 0.6 m (2 lines) to keep it short.
    "wall-pulse": ScenarioConfig(
        inclination_deg=90.0, **{**_PULSE_PAPER, "area_length": 1.0, "area_width": 0.6}
    ),
    # curved surfaces (the paper's future work: its robot exists to inspect aircraft fuselages).
    # A narrow-body fuselage (R = 1.88 m, e.g. the A320 family's 3.76 m width), robot outside,
    # axis horizontal; the scan area's centre at 110 deg from the crown, between the side and
    # the belly, where F_c (Eq. 1) peaks (~121 deg) and the skirt loses adhesion to curvature.
    # Scan lines along the axis (area_yaw 0): the sawtooth never turns, the pulse turns 90 deg.
    "fuselage-sawtooth": ScenarioConfig(
        surface="cylinder", radius=1.88, cylinder_axis="horizontal", cylinder_side="outside",
        area_angle_deg=110.0, **{**_SAWTOOTH_PAPER, "area_width": 0.2}),
    "fuselage-pulse": ScenarioConfig(
        surface="cylinder", radius=1.88, cylinder_axis="horizontal", cylinder_side="outside",
        area_angle_deg=110.0, **{**_PULSE_PAPER, "area_length": 1.0, "area_width": 0.6}),
    # inside a drainage pipe of 1.2 m diameter (R = 0.6 m, assumed: a common concrete pipe),
    # lines along the axis on its lower side, 135 deg from the top (local inclination 45 deg).
    # K = 1 (the paper's 0.66 is its ceiling's): the lower scan line lies at 42.6 deg, just
    # above the band where sliding friction at F_ref cannot hold the robot (26.6-40.7 deg at
    # K = 0.66); there K = 0.66 leaves sliding friction 0.36 N above the in-plane pull of
    # 14.7 N, less than the friction field's 1-sigma 0.45 N, and a skidding wheel (the servos'
    # gain mismatch) slides the robot down the pipe; K = 1 leaves 1.80 N (docs/REPRODUCTION.md)
    "pipe-sawtooth": ScenarioConfig(
        surface="cylinder", radius=0.6, cylinder_axis="horizontal", cylinder_side="inside",
        area_angle_deg=135.0, **{**_SAWTOOTH_PAPER, "k_comp": 1.0}),
}

#: the default scenario of each registered id
DEFAULT_SCENARIO = {"sawtooth": "paper-sawtooth-ceiling", "pulse": "paper-pulse-floor"}


def resolve_scenario(name: str | ScenarioConfig, overrides: Mapping[str, Any] | None = None,
                     *, also_valid: tuple[str, ...] = ()) -> ScenarioConfig:
    """The preset ``name`` (or a config) with ``overrides`` applied; errors name the bad key.

    ``also_valid``: the caller's own keywords, listed beside the fields when a key is unknown.
    """
    if isinstance(name, ScenarioConfig):
        base = name
    elif not isinstance(name, str):
        raise ValueError(f"scenario={name!r} must be a preset name or a ScenarioConfig; presets: "
                         f"{list(SCENARIOS)}")
    elif name in SCENARIOS:
        base = SCENARIOS[name]
    else:
        raise unknown_key_error("scenario", str(name), list(SCENARIOS))
    if not overrides:
        return base
    valid = [f for f in base.__dataclass_fields__]
    for key in overrides:
        if key not in valid:
            kind = "keyword argument" if also_valid else "scenario field"
            raise unknown_key_error(kind, key, valid + list(also_valid))
    data = {k: getattr(base, k) for k in valid}
    data.update(overrides)
    if data["surface"] == "cylinder" and "inclination_deg" not in overrides:
        data["inclination_deg"] = None  # a flat preset's own inclination: not given here
    if isinstance(data.get("area_origin"), list):
        data["area_origin"] = tuple(data["area_origin"])
    if isinstance(overrides.get("obstacles"), (list, tuple)):  # else ScenarioConfig says why
        data["obstacles"] = tuple(dict(o) if isinstance(o, Mapping) else o
                                  for o in overrides["obstacles"])
    return ScenarioConfig(**data)


@dataclass(frozen=True)
class RandomizationConfig:
    """Ranges of domain randomisation, as relative half-widths around the nominal value [-]."""

    mu: float = 0.15  # wheel friction mu_s and mu_k scaled by U(1-x, 1+x)
    mass: float = 0.05  # robot mass
    f_max: float = 0.10  # EDF maximum force
    edf_tau: float = 0.30  # EDF time constant
    servo_tau: float = 0.30  # servo time constant
    tether_mass: float = 0.30  # tether weight per length
    noise: float = 0.50  # every sensor sigma scaled by U(1-x, 1+x)
    start_position: float = 0.01  # start position offset, each axis U(-x, x) [m]
    start_yaw: float = 0.05  # start yaw offset U(-x, x) [rad]

    def __post_init__(self) -> None:
        for name in ("mu", "mass", "f_max", "edf_tau", "servo_tau", "tether_mass", "noise"):
            check_range(f"randomization.{name}", getattr(self, name), 0.0, 0.9)
        check_range("randomization.start_position", self.start_position, 0.0, 0.5)
        check_range("randomization.start_yaw", self.start_yaw, 0.0, math.pi)


__all__ = [
    "SCENARIOS", "ScenarioConfig", "RandomizationConfig", "resolve_scenario", "DEFAULT_SCENARIO",
]
