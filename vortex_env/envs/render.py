"""Drawing the env with pygame (imported lazily: only when a render mode is used).

Pixels exist only here; the rest of the project is in metres.
"""

from __future__ import annotations

import math
import os

import numpy as np

#: frame size [px]
SIZE = 600


class Renderer:
    """Draws the panel, path, reference point, robot and tether of a ``VortexClimbEnv``."""

    def __init__(self, env, mode: str) -> None:
        if mode == "rgb_array":
            os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        import pygame

        self.pg = pygame
        self.env, self.mode = env, mode
        pygame.init()
        if mode == "human":
            self.window = pygame.display.set_mode((SIZE, SIZE))
            pygame.display.set_caption("vortex_env")
            self.clock = pygame.time.Clock()
        self.canvas = pygame.Surface((SIZE, SIZE))
        x0, y0, x1, y1 = env.panel
        self.scale = 0.92 * SIZE / max(x1 - x0, y1 - y0)  # [px/m]
        self.origin = (0.5 * (x0 + x1), 0.5 * (y0 + y1))

    def px(self, x: float, y: float) -> tuple[int, int]:
        """Surface coordinates [m] to pixels (y up)."""
        return (int(SIZE / 2 + (x - self.origin[0]) * self.scale),
                int(SIZE / 2 - (y - self.origin[1]) * self.scale))

    def render(self):
        pg, env = self.pg, self.env
        c = self.canvas
        c.fill((245, 245, 240))
        x0, y0, x1, y1 = env.panel
        a, b = self.px(x0, y1), self.px(x1, y0)
        pg.draw.rect(c, (225, 228, 235), (a[0], a[1], b[0] - a[0], b[1] - a[1]))
        pts = np.asarray(env.trajectory.points)
        scan = np.asarray(env.trajectory.scan)
        step = max(1, len(pts) // 2000)
        for i in range(0, len(pts) - step, step):
            col = (40, 120, 220) if scan[i] else (170, 170, 170)
            pg.draw.line(c, col, self.px(*pts[i]), self.px(*pts[i + step]), 3 if scan[i] else 1)
        world = env.world
        if world is not None:
            tx, ty = env.tether_anchor
            rp = world.robot.position
            if env.scenario.tether != "none":
                pg.draw.line(c, (120, 80, 40), self.px(tx, ty), self.px(*world.tether.point), 2)
            ref = env.task.reference()
            pg.draw.circle(c, (230, 60, 60), self.px(*ref), 5)
            yaw = world.robot.yaw
            cy, sy = math.cos(yaw), math.sin(yaw)
            r = env.cfg.robot
            corners = [(r.length / 2, r.width / 2), (-r.length / 2, r.width / 2),
                       (-r.length / 2, -r.width / 2), (r.length / 2, -r.width / 2)]
            poly = [self.px(rp[0] + cy * u - sy * v, rp[1] + sy * u + cy * v) for u, v in corners]
            pg.draw.polygon(c, (60, 60, 70), poly, 2)
            tip = self.px(rp[0] + cy * r.length / 2, rp[1] + sy * r.length / 2)
            pg.draw.line(c, (230, 150, 30), self.px(*rp), tip, 3)
        if self.mode == "human":
            self.window.blit(c, (0, 0))
            pg.event.pump()
            pg.display.flip()
            self.clock.tick(env.metadata["render_fps"])
            return None
        return np.transpose(pg.surfarray.array3d(c), (1, 0, 2)).copy()

    def close(self) -> None:
        if self.mode == "human":
            self.pg.display.quit()
