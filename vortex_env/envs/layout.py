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
from vortex_env.envs.surfaces import check_unrolled_panel
from vortex_env.envs.task import CoverageTask
from vortex_env.physics.adhesion import critical_force, reference_force, sliding_margin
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


def warn_if_turns_slide(sc: ScenarioConfig, physics: PhysicsConfig,
                        waypoints: np.ndarray | None = None) -> None:
    """Warn (``UserWarning``) when sliding friction at F_ref cannot hold the robot on this
    inclination: it holds at rest, but every skid-steer turn slides it away down-slope
    (``physics.adhesion.sliding_margin`` < 0). On a cylinder the inclination varies: the
    least margin over the path's ``waypoints`` [m] (surface coordinates) is the one judged.
    Raising ``k_comp`` is the remedy."""
    r, g = physics.robot, physics.sim.gravity

    def margin_at(alpha: float) -> float:
        return sliding_margin(r.mass, r.mu_static, r.mu_kinetic, alpha, sc.k_comp, g)

    alpha = sc.alpha
    if sc.surface != "flat" and waypoints is not None and len(waypoints):
        from vortex_env.envs.surfaces import make_surface

        surface = make_surface(sc, g)
        alpha = min((surface.inclination_at(float(x), float(y)) for x, y in waypoints),
                    key=margin_at)
    margin = margin_at(alpha)
    # the friction field's two standard deviations of sliding friction at F_ref [N]
    f_ref = reference_force(critical_force(r.mass, r.mu_static, alpha, g), sc.k_comp)
    spread = 2.0 * physics.contact.mu_variation * r.mu_kinetic * (
        f_ref + r.mass * g * math.cos(alpha))
    where = (f"inclination_deg={sc.inclination_deg:g}" if sc.surface == "flat" else
             f"the local inclination {math.degrees(alpha):.4g} deg on the path")
    if margin < 0.0:
        warnings.warn(
            f"{where} with k_comp={sc.k_comp:g}: sliding "
            f"friction at F_ref falls {-margin:.2f} N short of gravity's in-plane pull, so a "
            "turning (skidding) robot slides away down-slope; raise k_comp", UserWarning,
            stacklevel=4)
    elif margin < spread:
        warnings.warn(
            f"{where} with k_comp={sc.k_comp:g}: sliding friction at F_ref holds only "
            f"{margin:.2f} N beyond gravity's in-plane pull, less than two standard deviations "
            f"of the friction field ({spread:.2f} N, contact.mu_variation): a turning robot may "
            "slide away where the surface grips less; raise k_comp", UserWarning, stacklevel=4)
