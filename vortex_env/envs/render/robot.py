"""Drawing what moves, each frame: the tether, the robot (body, EDF, wheels, heading) and p_ref.

Each function takes pygame (``pg``), the surface to draw on, the ``View`` and the env.
"""

from __future__ import annotations

import math

import numpy as np

from vortex_env.envs.render.layout import EDF_FRACTION, NODE_RADIUS, REF_RADIUS, WHEEL_WIDTH, C


def lifted(world) -> list[bool]:
    """Per wheel: lifted. The wheel loads are computed in the first physics step; before it
    (the reset frame) a wheel counts as lifted only if the whole robot is off the surface."""
    robot = world.robot
    if world.time > 0.0:
        return list(robot.lifted)
    return [robot.normal_force <= 0.0] * 4


def draw_tether(pg, c, view, env) -> None:
    """The chain's links, or a straight line anchor -> attachment point (red when taut), and
    the anchor; nothing without a tether."""
    if env.scenario.tether == "none":
        return
    tether = env.world.tether
    anchor = view.px(*env.tether_anchor)
    if getattr(tether, "links", None) and hasattr(tether, "nodes"):
        nodes = view.pxa(tether.nodes())
        pg.draw.lines(c, C["tether"], False, nodes.tolist(), 2)
        for q in nodes[1:-1]:
            pg.draw.circle(c, C["tether"], q, NODE_RADIUS)
    else:
        colour = C["taut"] if tether.extension > 0.0 else C["tether"]
        pg.draw.line(c, colour, anchor, view.px(*tether.point), 2)
    pg.draw.rect(c, C["anchor"], (anchor[0] - 5, anchor[1] - 5, 10, 10))


def draw_robot(pg, c, view, env) -> None:
    """Footprint, EDF (shaded by throttle), four wheels (a lifted one hollow red), heading."""
    robot = env.world.robot
    rcfg = getattr(env, "cfg", env.physics_cfg).robot
    x, y = robot.position
    yaw = robot.yaw
    cy, sy = math.cos(yaw), math.sin(yaw)

    def to_px(pts):
        pts = np.asarray(pts, dtype=float)
        return view.pxa(np.column_stack([x + cy * pts[:, 0] - sy * pts[:, 1],
                                         y + sy * pts[:, 0] + cy * pts[:, 1]])).tolist()

    hl, hw = 0.5 * rcfg.length, 0.5 * rcfg.width
    body = to_px([(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)])
    pg.draw.polygon(c, C["body"], body)
    pg.draw.polygon(c, C["body_edge"], body, 2)
    # EDF, shaded by throttle
    t = min(1.0, max(0.0, float(env.world.edf.throttle)))
    shade = tuple(int(a + (b - a) * t) for a, b in zip(C["edf_lo"], C["edf_hi"], strict=True))
    centre = view.px(x, y)
    r_edf = EDF_FRACTION * rcfg.width * view.scale
    pg.draw.circle(c, shade, centre, r_edf)
    pg.draw.circle(c, C["body_edge"], centre, r_edf, 1)
    # wheels
    wr, ww = float(rcfg.wheel_radius), 0.5 * WHEEL_WIDTH
    up = lifted(env.world)
    for k, (ox, oy) in enumerate(robot.wheel_offsets):
        quad = to_px([(ox + wr, oy + ww), (ox - wr, oy + ww), (ox - wr, oy - ww),
                      (ox + wr, oy - ww)])
        if up[k]:
            pg.draw.polygon(c, (255, 255, 255), quad)
            pg.draw.polygon(c, C["lifted"], quad, 2)
        else:
            pg.draw.polygon(c, C["wheel"], quad)
    # heading arrow: from the centre to beyond the front edge
    tip = (hl + 0.35 * hw, 0.0)
    shaft = to_px([(0.0, 0.0), (hl, 0.0)])
    pg.draw.line(c, C["heading"], shaft[0], shaft[1], 3)
    head = to_px([tip, (hl - 0.15 * hw, 0.3 * hw), (hl - 0.15 * hw, -0.3 * hw)])
    pg.draw.polygon(c, C["heading"], head)


def draw_reference(pg, c, view, env) -> None:
    """p_ref: a red ring with a white rim (drawn last: visible over the robot, which shows
    through it; its radius at most a third of the robot's length on screen)."""
    ref = view.px(*env.task.reference())
    robot_px = view.scale * env.physics_cfg.robot.length
    r = max(3, min(REF_RADIUS, int(robot_px / 3)))
    pg.draw.circle(c, (255, 255, 255), ref, r + 2, width=2)
    pg.draw.circle(c, C["ref"], ref, r, width=max(2, r // 2))
