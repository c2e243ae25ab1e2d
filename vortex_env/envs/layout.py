"""The layout of a scenario: its coverage path, trajectory and task, the panel, the tether's anchor
and length, and the start pose; planned once per scenario (at construction and when reset options
change it), a pure function of the configs."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from vortex_env import paths
from vortex_env.config import PhysicsConfig, TaskConfig
from vortex_env.envs.surfaces import check_unrolled_panel, make_surface
from vortex_env.envs.task import CoverageTask
from vortex_env.physics.adhesion import (
    compensator_gain,
    critical_force,
    sliding_friction_sigma,
    sliding_margin,
)
from vortex_env.scenarios import ScenarioConfig


@dataclass(frozen=True)
class Layout:
    """Everything an episode of one scenario starts from (SI units)."""

    path: paths.CoveragePath
    trajectory: paths.Trajectory
    task: CoverageTask
    max_steps: int  # control steps before truncation [-]
    panel: tuple[float, float, float, float]  # x0, y0, x1, y1 of the surface [m]
    tether_anchor: tuple[float, float]  # [m]
    tether_length: float  # [m]
    start_pose: tuple[float, float, float]  # x [m], y [m], yaw [rad]


def plan_layout(sc: ScenarioConfig, physics: PhysicsConfig, task_cfg: TaskConfig) -> Layout:
    """The layout of scenario ``sc``; a ``ValueError`` from the planner, or if the tether cannot
    reach the path's start."""
    common = dict(origin=sc.area_origin, yaw_deg=sc.area_yaw_deg, p_offset=sc.p_offset,
                  obstacles=sc.obstacles, robot_length=physics.robot.length,
                  inflate_radius=physics.robot.half_diagonal)
    if sc.path == "sawtooth":
        path = paths.sawtooth(sc.area_length, sc.area_width, sc.zeta, s_offset=sc.s_offset,
                              **common)
    else:
        path = paths.pulse(sc.area_length, sc.area_width, sc.zeta, **common)
    trajectory = path.trajectory(physics.sim.control_dt, v_scan=sc.v_scan,
                                 v_transit=sc.v_transit, pause=sc.pause)
    wps = np.asarray(path.waypoints)
    lo, hi = wps.min(axis=0), wps.max(axis=0)
    tc = physics.tether
    anchor = tc.anchor if tc.anchor is not None else (
        0.5 * (lo[0] + hi[0]), hi[1] + tc.anchor_margin)
    dist = np.hypot(wps[:, 0] - anchor[0], wps[:, 1] - anchor[1])
    far = float(np.max(dist))
    length = tc.length if tc.length is not None else far + tc.slack  # [m]
    # the cable ends at the attachment point, |attach_x| from the robot centre: it must reach
    # every waypoint with the robot facing either way
    need = dist + abs(tc.attach_x)
    k = int(np.argmax(need))
    if sc.tether != "none" and length < need[k]:
        raise ValueError(f"tether.length={length!r} m does not reach waypoint {path.names[k]} "
                         f"({dist[k]:.3g} m from the anchor, plus {abs(tc.attach_x):g} m to the "
                         f"attachment point); allowed >= {need[k]:.3g} m")
    task = CoverageTask(path, trajectory, task_cfg, sc.reference, sc.zeta)
    m = task_cfg.panel_margin
    panel = (lo[0] - m, lo[1] - m, hi[0] + m, hi[1] + m)
    check_unrolled_panel(sc, panel)
    d0 = wps[1] - wps[0]
    return Layout(path=path, trajectory=trajectory, task=task,
                  max_steps=int(math.ceil(sc.time_limit_factor * task.n)),
                  panel=panel,
                  tether_anchor=(float(anchor[0]), float(anchor[1])), tether_length=length,
                  start_pose=(float(wps[0, 0]), float(wps[0, 1]), math.atan2(d0[1], d0[0])))


def path_inclinations(sc: ScenarioConfig, g: float, waypoints: np.ndarray | None) -> list[float]:
    """The inclinations [rad] a robot meets on the path: the flat panel's, or a cylinder's
    local inclination at each of the path's ``waypoints`` [m] (surface coordinates)."""
    if sc.surface == "flat" or waypoints is None or not len(waypoints):
        return [sc.alpha]
    surface = make_surface(sc, g)
    return [surface.inclination_at(float(x), float(y)) for x, y in waypoints]


def scenario_k_comp(sc: ScenarioConfig, physics: PhysicsConfig,
                    waypoints: np.ndarray | None = None) -> float:
    """The compensator gain K [-] the scenario runs with: ``sc.k_comp`` when set, else the
    default K (``physics.adhesion.compensator_gain``, with the friction field's spread
    ``physics.contact.mu_variation``) at the least favourable inclination on the path."""
    if sc.k_comp is not None:
        return float(sc.k_comp)
    r, g = physics.robot, physics.sim.gravity
    return max(compensator_gain(r.mass, r.mu_static, r.mu_kinetic, a,
                                physics.contact.mu_variation, g)
               for a in path_inclinations(sc, g, waypoints))


def warn_if_turns_slide(sc: ScenarioConfig, physics: PhysicsConfig,
                        waypoints: np.ndarray | None = None,
                        k_comp: float | None = None) -> None:
    """Warn (``UserWarning``) when sliding friction at F_ref cannot hold the robot on this
    inclination: it holds at rest, but every skid-steer turn slides it away down-slope
    (``physics.adhesion.sliding_margin`` < 0). On a cylinder the inclination varies: the
    least margin over the path's ``waypoints`` [m] (surface coordinates) is the one judged.
    ``k_comp``: the K judged (None: ``scenario_k_comp``'s). Raising it is the remedy, except
    where even K = 1 falls short (26.6-36.8 deg with the SPEC's mu; up to 31.0 deg F_c is 0,
    static friction alone holding the robot at rest, and F_ref is 0 for any K)."""
    r, g = physics.robot, physics.sim.gravity
    k = scenario_k_comp(sc, physics, waypoints) if k_comp is None else k_comp

    def margin_at(alpha: float, k: float = k) -> float:
        return sliding_margin(r.mass, r.mu_static, r.mu_kinetic, alpha, k, g)

    def spread_at(alpha: float, k: float = k) -> float:  # two standard deviations [N]
        return 2.0 * sliding_friction_sigma(r.mass, r.mu_static, r.mu_kinetic, alpha, k,
                                            physics.contact.mu_variation, g)

    alpha = min(path_inclinations(sc, g, waypoints), key=margin_at)
    margin, spread = margin_at(alpha), spread_at(alpha)
    if margin >= spread:
        return
    where = (f"inclination_deg={sc.inclination_deg:g}" if sc.surface == "flat" else
             f"the local inclination {math.degrees(alpha):.4g} deg on the path")
    # the remedy, unless K = 1 (the largest) would fall short of the same bound too
    if critical_force(r.mass, r.mu_static, alpha, g) <= 0.0:
        remedy = ("F_ref = F_c (K + 1) is 0 here (static friction alone holds the robot at "
                  "rest), so no k_comp helps")
    elif margin_at(alpha, 1.0) < (0.0 if margin < 0.0 else spread_at(alpha, 1.0)):
        remedy = f"no k_comp helps (k_comp=1, the largest, leaves {margin_at(alpha, 1.0):.2f} N)"
    else:
        remedy = "raise k_comp"
    if margin < 0.0:
        warnings.warn(
            f"{where} with k_comp={k:.3g}: sliding "
            f"friction at F_ref falls {-margin:.2f} N short of gravity's in-plane pull, so a "
            f"turning (skidding) robot slides away down-slope; {remedy}", UserWarning,
            stacklevel=4)
    else:
        warnings.warn(
            f"{where} with k_comp={k:.3g}: sliding friction at F_ref holds only "
            f"{margin:.2f} N beyond gravity's in-plane pull, less than two standard deviations "
            f"of the friction field ({spread:.2f} N, contact.mu_variation): a turning robot may "
            f"slide away where the surface grips less; {remedy}", UserWarning, stacklevel=4)
