"""``Renderer``: pygame, the window, and the per-episode layers, composing each frame.

The background and the path layer are rebuilt when the env's path or scenario changes; the
coverage and trail layers are per episode (new when the env's world changes, or when coverage
was reset under us), drawn incrementally and composed into ``cached`` only where a cell is
newly covered. A frame is ``cached`` plus the tether, robot, p_ref, charts and text panel.
"""

from __future__ import annotations

import math
import os
import warnings

import numpy as np

from vortex_env.envs.render.charts import draw_charts
from vortex_env.envs.render.geometry import View, cell_quads
from vortex_env.envs.render.history import History, X, Y
from vortex_env.envs.render.hud import Fonts, draw_info
from vortex_env.envs.render.layout import SIZE, TRAIL_STEP_PX, TRAIL_WIDTH, C
from vortex_env.envs.render.robot import draw_reference, draw_robot, draw_tether
from vortex_env.envs.render.scene import build_background, build_path_layer

#: SDL video drivers that draw off-screen: a "human" window on them is not visible
HEADLESS_DRIVERS = ("offscreen", "dummy")

class Renderer:
    """Draws the panel, path, coverage, p_ref, robot and tether of a ``VortexClimbEnv``."""

    def __init__(self, env, mode: str) -> None:
        if mode not in ("rgb_array", "human"):
            raise ValueError(f"render mode {mode!r}; choose 'rgb_array' or 'human'")
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        self.pg = pygame
        self.env, self.mode = env, mode
        pygame.font.init()  # no pygame.init(): the mixer (audio) is not needed
        self.window = None
        self.clock = None
        if mode == "human":
            self._open_window()
        # the frame: 24-bit with R, G, B byte order, so that rgb_array is one memcpy
        self.canvas = pygame.Surface((SIZE, SIZE), 0, 24, (0xFF, 0xFF00, 0xFF0000, 0))
        self.history: History = env.render_history  # recorded by the env every step
        self.fonts = Fonts(pygame)
        self.view = None
        self._path = self._scenario = None  # what the static surfaces were drawn for
        self._world = None  # the episode the layers belong to
        self.bg = self.path_layer = self.cov_layer = self.trail_layer = None
        self.cached = None

    # ------------------------------------------------------------------ window
    def _open_window(self) -> None:
        pg = self.pg
        try:
            pg.display.init()
            self.window = pg.display.set_mode((SIZE, SIZE))
        except pg.error as exc:
            warnings.warn(f"vortex_env render_mode='human': no display ({exc}); drawing "
                          "off-screen with SDL_VIDEODRIVER=dummy", RuntimeWarning, stacklevel=4)
            pg.display.quit()
            os.environ["SDL_VIDEODRIVER"] = "dummy"
            pg.display.init()
            self.window = pg.display.set_mode((SIZE, SIZE))
        if pg.display.get_driver() in HEADLESS_DRIVERS and "SDL_VIDEODRIVER" not in os.environ:
            # SDL fell back to drawing off-screen by itself (no X11/Wayland display): say so
            warnings.warn(f"vortex_env render_mode='human': no display (SDL video driver "
                          f"{pg.display.get_driver()!r}); the window is not visible. Use "
                          "render_mode='rgb_array' (or --video) on a headless machine",
                          RuntimeWarning, stacklevel=4)
        pg.display.set_caption("vortex_env")
        self.clock = pg.time.Clock()

    # ------------------------------------------------------------------ static parts
    def _build_static(self) -> None:
        """Background (panel, grid, scan area, obstacles, labels) and path layer, per scenario."""
        pg, env = self.pg, self.env
        self.view = View(env.panel, env.tether_anchor)
        self.bg = build_background(pg, self.fonts, self.view, env)
        self.path_layer = build_path_layer(pg, self.fonts, self.view, env.path)
        self.quads = cell_quads(env.task, self.view)
        self._path, self._scenario = env.path, env.scenario
        self._world = None  # forces fresh layers

    # ------------------------------------------------------------------ per-episode layers
    def _new_episode(self) -> None:
        pg = self.pg
        self.cov_layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
        self.trail_layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
        self.drawn = np.zeros(len(self.env.task.covered), dtype=bool)
        self.trail_last = None  # pixel of the trail's last point
        self.trail_done = 0  # samples of the history already drawn into the trail
        self._world = self.env.world
        self._compose()

    def _compose(self, rect=None) -> None:
        """``cached`` = background + coverage + path + trail, all of it or only within ``rect``."""
        if rect is None:
            self.cached = self.bg.copy()
            rect = self.cached.get_rect()
        else:
            rect = rect.clip(self.cached.get_rect())
            self.cached.blit(self.bg, rect.topleft, rect)
        for layer in (self.cov_layer, self.path_layer, self.trail_layer):
            self.cached.blit(layer, rect.topleft, rect)

    def _update_layers(self) -> None:
        pg, env = self.pg, self.env
        covered = np.asarray(env.task.covered, dtype=bool)
        if covered.shape != self.drawn.shape or (self.drawn & ~covered).any():
            self._new_episode()  # coverage was reset under us
            covered = np.asarray(env.task.covered, dtype=bool)
        new = np.flatnonzero(covered & ~self.drawn)
        dirty = None
        if len(new):
            for k in new:
                pg.draw.polygon(self.cov_layer, C["covered"], self.quads[k].tolist())
            self.drawn[new] = True
            q = self.quads[new].reshape(-1, 2)
            lo, hi = np.floor(q.min(axis=0)) - 2, np.ceil(q.max(axis=0)) + 2
            dirty = pg.Rect(int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1]))
        if env.world is None:
            if dirty is not None:
                self._compose(dirty)
            return
        segments = self._trail_segments()
        for segment in segments:
            pg.draw.line(self.trail_layer, C["trail"], *segment, TRAIL_WIDTH)
        if dirty is not None:
            self._compose(dirty)  # includes the new trail segments where they overlap
        for segment in segments:
            pg.draw.line(self.cached, C["trail"], *segment, TRAIL_WIDTH)

    def _trail_segments(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The trail's new segments [px]: the positions recorded since the last frame, a point
        wherever the robot has moved ``TRAIL_STEP_PX`` on screen since the previous one."""
        h = self.history.samples
        if self.trail_done > len(h):  # the history was cleared under us: start the trail again
            self.trail_last, self.trail_done = None, 0
        px = self.view.px
        segments = []
        last = self.trail_last
        for x, y in h[self.trail_done:, [X, Y]].tolist():
            p = px(x, y)
            if last is None:
                last = p
            elif math.dist(p, last) >= TRAIL_STEP_PX:
                segments.append((last, p))
                last = p
        self.trail_last, self.trail_done = last, len(h)
        return segments

    # ------------------------------------------------------------------ frame
    def render(self):
        pg, env = self.pg, self.env
        if self.mode == "human" and self.window is None:
            return None  # the window was closed
        if env.path is not self._path or env.scenario is not self._scenario:
            self._build_static()
        if self._world is None or env.world is not self._world:
            self._new_episode()
        self._update_layers()
        c = self.canvas
        c.blit(self.cached, (0, 0))
        if env.world is not None:
            draw_tether(pg, c, self.view, env)
            draw_robot(pg, c, self.view, env)
            draw_reference(pg, c, self.view, env)  # on top: p_ref stays visible over the robot
        if env.world is not None:
            draw_charts(pg, self.fonts, c, self.history)
        draw_info(pg, self.fonts, c, env)
        if self.mode == "human":
            self.window.blit(c, (0, 0))
            for event in pg.event.get():
                if event.type == pg.QUIT:
                    self.close()
                    return None
            pg.display.flip()
            self.clock.tick(env.metadata["render_fps"])
            return None
        buf = c.get_buffer()
        frame = np.frombuffer(buf, dtype=np.uint8).reshape(SIZE, c.get_pitch())[:, :3 * SIZE]
        frame = frame.reshape(SIZE, SIZE, 3).copy()
        del buf  # unlocks the surface
        return frame

    def close(self) -> None:
        if self.mode == "human" and self.window is not None:
            self.pg.display.quit()
            self.window = None
