"""Drawing the env with pygame (imported lazily: only when a render mode is used).

Pixels exist only here; the rest of the project is in metres. A frame (``SIZE`` x ``SIZE``) shows:

* a header: scenario name, surface (floor / wall / ceiling / inclined, with alpha), tether model;
* the panel (light grey, with a 0.1 m grid and a scale bar), its down-slope arrow (none on a floor
  or ceiling: the word "floor" / "ceiling" instead), the scan area (pale blue), obstacles (dark);
* the planned path: scan segments thick blue, transit segments thin grey, the start marked;
* the coverage swept so far (the covered cells of the scan strips, green) and the robot's trail;
* the tether: a straight line anchor -> attachment point (lumped; red when taut) or the chain's
  links (chain), and the anchor;
* the reference point p_ref (red dot), the robot's footprint, its EDF (shaded by throttle), its
  four wheels (black; a lifted wheel hollow red) and heading arrow;
* a text panel: surface, F_VA / F_ref, throttle, speed / v_ref, segment, time, coverage, tether
  pull, and a colour legend.

Cost: the background (panel, grid, scan area, path, labels) is drawn once per scenario onto a
surface; the coverage cells and the trail are drawn incrementally onto layers, composed into a
cached surface only when a cell is newly covered; each frame blits that cache and draws the
tether, reference, robot and text (about 1 ms per frame at 600 x 600).

``rgb_array`` needs no display at all (surfaces and fonts only); ``human`` opens a pygame window
and falls back to SDL's dummy video driver (with a warning) where there is no display.
"""

from __future__ import annotations

import math
import os
import warnings

import numpy as np

from vortex_env.envs.task import KIND_NAMES

#: frame size [px]
SIZE = 600
#: outer margin, header strip, strip charts, text panel and legend heights [px]
MARGIN, HEADER_H, CHART_H, INFO_H, LEGEND_H = 10, 30, 88, 112, 24
#: top of the legend, the text panel and the charts; bottom of the panel view [px]
LEGEND_TOP = SIZE - LEGEND_H
INFO_TOP = LEGEND_TOP - INFO_H
CHART_TOP = INFO_TOP - 6 - CHART_H
VIEW_TOP, VIEW_BOTTOM = HEADER_H + 4, CHART_TOP - 6
#: time window of the strip charts [s], and their history buffer length [samples]
CHART_WINDOW, HISTORY_LEN = 20.0, 4096
#: smallest y span of the force chart [N] and top of the speed chart's range [m/s]
FORCE_MIN_SPAN, SPEED_MIN_TOP = 2.0, 0.08
#: font sizes (pygame's default font, in its size units) of the header, text panel, small labels
FONT_HEADER, FONT_INFO, FONT_SMALL = 24, 21, 17
#: scan-segment and transit-segment line widths, trail width [px]
SCAN_WIDTH, TRANSIT_WIDTH, TRAIL_WIDTH = 4, 2, 1
#: reference-point radius, chain node radius [px]
REF_RADIUS, NODE_RADIUS = 6, 2
#: wheel drawn as a rectangle 2 r long and this wide [m]
WHEEL_WIDTH = 0.025
#: EDF circle radius as a fraction of the robot width [-]
EDF_FRACTION = 0.32
#: the robot's trail gets a new point when it has moved this far on screen [px]
TRAIL_STEP_PX = 1.5
#: grid spacing on the panel [m]
GRID_STEP = 0.1
#: inclinations closer than this to 0 or 180 deg count as floor / ceiling (no down-slope) [deg]
FLAT_TOL_DEG = 1e-6

#: colours (RGB, or RGBA for layers)
C = {
    "bg": (250, 250, 247), "panel": (226, 229, 235), "panel_edge": (120, 126, 140),
    "grid": (212, 216, 224), "area": (200, 220, 242), "area_edge": (90, 130, 190),
    "obstacle": (90, 90, 96), "scan": (25, 95, 205), "transit": (125, 125, 125),
    "covered": (40, 170, 80, 150), "trail": (45, 45, 45, 255), "ref": (225, 35, 35),
    "body": (246, 196, 96), "body_edge": (60, 50, 30), "wheel": (25, 25, 25),
    "lifted": (225, 30, 30), "heading": (15, 15, 15),
    "tether": (150, 95, 40), "taut": (215, 40, 40), "anchor": (50, 50, 50),
    "text": (25, 25, 30), "muted": (95, 95, 105), "info_bg": (238, 239, 243),
    "arrow": (170, 60, 30), "edf_lo": (235, 235, 235), "edf_hi": (60, 110, 200),
}


def surface_name(inclination_deg: float) -> str:
    """'floor', 'ceiling', 'wall' or 'slope' / 'overhang' for an inclination [deg]."""
    a = float(inclination_deg)
    if a <= FLAT_TOL_DEG:
        return "floor"
    if a >= 180.0 - FLAT_TOL_DEG:
        return "ceiling"
    if abs(a - 90.0) <= FLAT_TOL_DEG:
        return "wall"
    return "slope" if a < 90.0 else "overhang"


def _nice_length(span: float) -> float:
    """A 1-2-5 length near a fifth of ``span`` for the scale bar [m]."""
    target = max(span / 5.0, 1e-6)
    e = 10.0 ** math.floor(math.log10(target))
    for m in (5.0, 2.0, 1.0):
        if m * e <= target:
            return m * e
    return e


def _lifted(world) -> list[bool]:
    """Per wheel: lifted. The wheel loads are computed in the first physics step; before it
    (the reset frame) a wheel counts as lifted only if the whole robot is off the surface."""
    robot = world.robot
    if world.time > 0.0:
        return list(robot.lifted)
    return [robot.normal_force <= 0.0] * 4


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
        self.hist = np.zeros((HISTORY_LEN, 5))  # time, F_VA, F_ref, |v|, v_ref
        self.n_hist = 0
        self.font_header = pygame.font.Font(None, FONT_HEADER)
        self.font = pygame.font.Font(None, FONT_INFO)
        self.font_small = pygame.font.Font(None, FONT_SMALL)
        self._text_cache: dict[tuple, object] = {}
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
        pg.display.set_caption("vortex_env")
        self.clock = pg.time.Clock()

    # ------------------------------------------------------------------ geometry
    def _layout(self) -> None:
        """Scale [px/m] and offset fitting the panel (and tether anchor) in the view area."""
        env = self.env
        x0, y0, x1, y1 = (float(v) for v in env.panel)
        ax, ay = env.tether_anchor
        x0, x1 = min(x0, ax), max(x1, ax)
        y0, y1 = min(y0, ay), max(y1, ay)
        w = SIZE - 2 * MARGIN
        h = VIEW_BOTTOM - VIEW_TOP
        self.scale = min(w / (x1 - x0), h / (y1 - y0))  # [px/m]
        self.ox = MARGIN + 0.5 * (w - self.scale * (x1 - x0)) - self.scale * x0
        self.oy = VIEW_TOP + 0.5 * (h - self.scale * (y1 - y0)) + self.scale * y1

    def px(self, x: float, y: float) -> tuple[float, float]:
        """Surface coordinates [m] to pixels (y up on the surface, down on screen)."""
        return (self.ox + x * self.scale, self.oy - y * self.scale)

    def pxa(self, pts) -> np.ndarray:
        """(N, 2) surface points [m] to (N, 2) pixel coordinates."""
        p = np.asarray(pts, dtype=float).reshape(-1, 2)
        return np.column_stack([self.ox + p[:, 0] * self.scale, self.oy - p[:, 1] * self.scale])

    # ------------------------------------------------------------------ static parts
    def _build_static(self) -> None:
        """Background (panel, grid, scan area, obstacles, labels) and path layer, per scenario."""
        pg, env = self.pg, self.env
        self._layout()
        bg = pg.Surface((SIZE, SIZE))
        bg.fill(C["bg"])
        x0, y0, x1, y1 = (float(v) for v in env.panel)
        (ax, ay), (bx, by) = self.px(x0, y1), self.px(x1, y0)
        panel = pg.Rect(round(ax), round(ay), round(bx - ax), round(by - ay))
        pg.draw.rect(bg, C["panel"], panel)
        for gx in np.arange(math.ceil(x0 / GRID_STEP), math.floor(x1 / GRID_STEP) + 1):
            u = self.px(gx * GRID_STEP, 0.0)[0]
            pg.draw.line(bg, C["grid"], (u, panel.top), (u, panel.bottom - 1))
        for gy in np.arange(math.ceil(y0 / GRID_STEP), math.floor(y1 / GRID_STEP) + 1):
            v = self.px(0.0, gy * GRID_STEP)[1]
            pg.draw.line(bg, C["grid"], (panel.left, v), (panel.right - 1, v))
        pg.draw.rect(bg, C["panel_edge"], panel, 2)
        path = env.path
        corners = self.pxa(path.corners)
        pg.draw.polygon(bg, C["area"], corners.tolist())
        self._dashed_polygon(bg, C["area_edge"], corners)
        from vortex_env.paths.obstacles import parse_obstacles

        for shape in parse_obstacles(path.obstacles):
            pg.draw.polygon(bg, C["obstacle"], self.pxa(shape.outline()).tolist())
        self._draw_scale_bar(bg, panel, x1 - x0)
        self._draw_slope(bg, panel)
        sc = env.scenario
        tether = {"none": "no tether", "lumped": "lumped tether", "chain": "chain tether"}.get(
            sc.tether, sc.tether)
        right = self.font.render(f"{self._surface_text()}   ·   {tether}", True, C["muted"])
        bg.blit(right, (SIZE - MARGIN - right.get_width(),
                        (HEADER_H - right.get_height()) // 2 + 2))
        title = self._fit(self._scenario_name(), SIZE - 2 * MARGIN - right.get_width() - 16)
        bg.blit(title, (MARGIN, (HEADER_H - title.get_height()) // 2 + 2))
        self._draw_legend(bg)
        self.bg = bg
        # path layer
        layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
        wps = self.pxa(path.waypoints)
        scan = np.asarray(path.scan_segments, dtype=bool)
        for i in np.flatnonzero(~scan):
            pg.draw.line(layer, C["transit"], wps[i], wps[i + 1], TRANSIT_WIDTH)
        for i in np.flatnonzero(scan):
            pg.draw.line(layer, C["scan"], wps[i], wps[i + 1], SCAN_WIDTH)
        pg.draw.circle(layer, C["scan"], wps[0], 5, 2)
        label = self.font_small.render("start", True, C["scan"])
        layer.blit(label, (wps[0][0] - label.get_width() // 2, wps[0][1] + 7))
        self.path_layer = layer
        self._build_cells()
        self._path, self._scenario = env.path, env.scenario
        self._world = None  # forces fresh layers

    def _fit(self, text: str, width: int):
        """``text`` rendered in the header font, else the smaller fonts, else cut with '…'."""
        for font in (self.font_header, self.font, self.font_small):
            surf = font.render(text, True, C["text"])
            if surf.get_width() <= width:
                return surf
        while len(text) > 1 and surf.get_width() > width:
            text = text[:-1]
            surf = self.font_small.render(text.rstrip() + "…", True, C["text"])
        return surf

    def _scenario_name(self) -> str:
        """The preset's name, or the nearest preset's with the changed fields (the env keeps
        only the resolved ``ScenarioConfig``)."""
        from vortex_env.scenarios import SCENARIOS

        sc = self.env.scenario
        given = getattr(self.env, "scenario_name", None)
        if isinstance(given, str):
            return given
        best, best_diff = None, None
        for name, cfg in SCENARIOS.items():
            diff = [f for f in cfg.__dataclass_fields__ if getattr(cfg, f) != getattr(sc, f)]
            if best_diff is None or len(diff) < len(best_diff):
                best, best_diff = name, diff
        if not best_diff:
            return best
        shown = ", ".join(f"{f}={getattr(sc, f):g}" if isinstance(getattr(sc, f), float)
                          else f"{f}={getattr(sc, f)}" if isinstance(getattr(sc, f), (str, bool))
                          else f for f in best_diff[:2])
        more = f" +{len(best_diff) - 2}" if len(best_diff) > 2 else ""
        return f"{best} ({shown}{more})"

    def _surface_text(self) -> str:
        a = float(self.env.scenario.inclination_deg)
        return f"{surface_name(a)}, α = {a:g}°"

    def _dashed_polygon(self, surf, colour, pts: np.ndarray, dash: float = 6.0) -> None:
        pg = self.pg
        ring = np.vstack([pts, pts[:1]])
        for p, q in zip(ring[:-1], ring[1:], strict=True):
            d = float(np.hypot(*(q - p)))
            n = max(1, int(d / dash))
            for k in range(0, n, 2):
                a = p + (q - p) * (k / n)
                b = p + (q - p) * (min(k + 1, n) / n)
                pg.draw.line(surf, colour, a, b, 2)

    def _draw_scale_bar(self, surf, panel, span: float) -> None:
        pg = self.pg
        length = _nice_length(span)
        w = length * self.scale
        x, y = panel.left + 10, panel.bottom - 12
        pg.draw.line(surf, C["text"], (x, y), (x + w, y), 3)
        for u in (x, x + w):
            pg.draw.line(surf, C["text"], (u, y - 5), (u, y + 5), 2)
        text = self.font_small.render(f"{length:g} m", True, C["text"])
        surf.blit(text, (x + w + 6, y - text.get_height() // 2))

    def _draw_slope(self, surf, panel) -> None:
        """Down-slope arrow (in the surface frame down-slope is -y) or 'floor' / 'ceiling'."""
        pg = self.pg
        name = surface_name(self.env.scenario.inclination_deg)
        if name in ("floor", "ceiling"):
            text = self.font.render(name, True, C["arrow"])
            surf.blit(text, (panel.right - text.get_width() - 10, panel.top + 8))
            return
        x, top, length = panel.right - 18, panel.top + 10, 46
        pg.draw.line(surf, C["arrow"], (x, top), (x, top + length), 4)
        pg.draw.polygon(surf, C["arrow"], [(x - 8, top + length - 10), (x + 8, top + length - 10),
                                           (x, top + length + 4)])
        a = math.radians(float(self.env.scenario.inclination_deg))
        for k, line in enumerate(("down-slope", f"g sin α = {9.81 * math.sin(a):.1f} m/s²")):
            text = self.font_small.render(line, True, C["arrow"])
            surf.blit(text, (x - 14 - text.get_width(), top + 4 + 16 * k))

    def _draw_legend(self, surf) -> None:
        pg = self.pg
        y = LEGEND_TOP + LEGEND_H // 2
        x = MARGIN + 2
        items = [("line", C["scan"], "scan path"), ("line", C["transit"], "transit"),
                 ("box", C["covered"], "covered"), ("line", C["trail"], "trail"),
                 ("dot", C["ref"], "p_ref"), ("wheel", C["lifted"], "lifted wheel"),
                 ("line", C["tether"], "tether"), ("anchor", C["anchor"], "anchor")]
        for kind, colour, label in items:
            rgb = colour[:3]
            if kind == "line":
                pg.draw.line(surf, rgb, (x, y), (x + 16, y), 4 if label == "scan path" else 2)
            elif kind == "box":
                pg.draw.rect(surf, (150, 210, 165), (x, y - 6, 16, 12))
            elif kind == "dot":
                pg.draw.circle(surf, rgb, (x + 8, y), 5)
            elif kind == "wheel":
                pg.draw.rect(surf, rgb, (x + 3, y - 6, 10, 12), 2)
            else:
                pg.draw.rect(surf, rgb, (x + 3, y - 5, 10, 10))
            text = self.font_small.render(label, True, C["muted"])
            surf.blit(text, (x + 20, y - text.get_height() // 2 + 1))
            x += 20 + text.get_width() + 12

    def _build_cells(self) -> None:
        """Pixel quads of every coverage cell of the scan strips (each cell_len x zeta)."""
        task = self.env.task
        cell = float(task.cfg.coverage_cell)
        half = 0.5 * float(task.zeta)
        quads = np.zeros((len(task.covered), 4, 2))
        for j in task.scan_segs.tolist():
            off, n = task._cell_offset[j], task._n_cells[j]
            a, u, length = task.seg_a[j], task.seg_u[j], float(task.seg_len[j])
            nrm = np.array([-u[1], u[0]])
            s0 = np.arange(n) * cell
            s1 = np.minimum(s0 + cell, length)
            s1[-1] = length
            p0, p1 = a + s0[:, None] * u, a + s1[:, None] * u
            q = np.stack([p0 - half * nrm, p1 - half * nrm, p1 + half * nrm, p0 + half * nrm],
                         axis=1)
            quads[off:off + n] = self.pxa(q.reshape(-1, 2)).reshape(n, 4, 2)
        self.quads = quads

    # ------------------------------------------------------------------ per-episode layers
    def _new_episode(self) -> None:
        pg = self.pg
        self.cov_layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
        self.trail_layer = pg.Surface((SIZE, SIZE), pg.SRCALPHA)
        self.drawn = np.zeros(len(self.env.task.covered), dtype=bool)
        self.trail_last = None
        self.n_hist = 0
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
        p = self.px(*env.world.robot.position)
        segment = None
        if self.trail_last is None:
            self.trail_last = p
        elif math.dist(p, self.trail_last) >= TRAIL_STEP_PX:
            segment = (self.trail_last, p)
            self.trail_last = p
        if segment is not None:
            pg.draw.line(self.trail_layer, C["trail"], *segment, TRAIL_WIDTH)
        if dirty is not None:
            self._compose(dirty)  # includes the new trail segment where it overlaps
        if segment is not None:
            pg.draw.line(self.cached, C["trail"], *segment, TRAIL_WIDTH)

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
            self._draw_tether(c)
            self._draw_robot(c)
            ref = self.px(*env.task.reference())  # on top: p_ref stays visible over the robot
            pg.draw.circle(c, (255, 255, 255), ref, REF_RADIUS + 2)
            pg.draw.circle(c, C["ref"], ref, REF_RADIUS)
        self._draw_charts(c)
        self._draw_info(c)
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

    def _draw_tether(self, c) -> None:
        pg, env = self.pg, self.env
        if env.scenario.tether == "none":
            return
        tether = env.world.tether
        anchor = self.px(*env.tether_anchor)
        if getattr(tether, "links", None) and hasattr(tether, "nodes"):
            nodes = self.pxa(tether.nodes())
            pg.draw.lines(c, C["tether"], False, nodes.tolist(), 2)
            for q in nodes[1:-1]:
                pg.draw.circle(c, C["tether"], q, NODE_RADIUS)
        else:
            colour = C["taut"] if tether.extension > 0.0 else C["tether"]
            pg.draw.line(c, colour, anchor, self.px(*tether.point), 2)
        pg.draw.rect(c, C["anchor"], (anchor[0] - 5, anchor[1] - 5, 10, 10))

    def _draw_robot(self, c) -> None:
        pg, env = self.pg, self.env
        robot = env.world.robot
        rcfg = getattr(env, "cfg", env.physics_cfg).robot
        x, y = robot.position
        yaw = robot.yaw
        cy, sy = math.cos(yaw), math.sin(yaw)

        def to_px(pts):
            pts = np.asarray(pts, dtype=float)
            return self.pxa(np.column_stack([x + cy * pts[:, 0] - sy * pts[:, 1],
                                             y + sy * pts[:, 0] + cy * pts[:, 1]])).tolist()

        hl, hw = 0.5 * rcfg.length, 0.5 * rcfg.width
        body = to_px([(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)])
        pg.draw.polygon(c, C["body"], body)
        pg.draw.polygon(c, C["body_edge"], body, 2)
        # EDF, shaded by throttle
        t = min(1.0, max(0.0, float(env.world.edf.throttle)))
        shade = tuple(int(a + (b - a) * t) for a, b in zip(C["edf_lo"], C["edf_hi"], strict=True))
        centre = self.px(x, y)
        r_edf = EDF_FRACTION * rcfg.width * self.scale
        pg.draw.circle(c, shade, centre, r_edf)
        pg.draw.circle(c, C["body_edge"], centre, r_edf, 1)
        # wheels
        wr, ww = float(rcfg.wheel_radius), 0.5 * WHEEL_WIDTH
        lifted = _lifted(env.world)
        for k, (ox, oy) in enumerate(robot.wheel_offsets):
            quad = to_px([(ox + wr, oy + ww), (ox - wr, oy + ww), (ox - wr, oy - ww),
                          (ox + wr, oy - ww)])
            if lifted[k]:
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

    def _record(self) -> None:
        """Append the current sample to the strip-chart history (once per simulated time)."""
        env = self.env
        world, task = env.world, env.task
        t = float(world.time)
        n = self.n_hist
        if n and self.hist[n - 1, 0] == t:
            return
        if n == HISTORY_LEN:  # keep the newer half
            half = HISTORY_LEN // 2
            self.hist[:half] = self.hist[half:]
            n = half
        self.hist[n] = (t, float(world.edf.force), float(env.f_ref),
                        abs(float(world.robot.forward_speed())), float(task.v_ref[task.idx]))
        self.n_hist = n + 1

    def _draw_charts(self, c) -> None:
        """Strip charts of the last ``CHART_WINDOW`` seconds: F_VA with F_ref, |v| with v_ref."""
        if self.env.world is None:
            return
        self._record()
        h = self.hist[: self.n_hist]
        t_now = h[-1, 0]
        t0 = max(0.0, t_now - CHART_WINDOW)
        h = h[np.searchsorted(h[:, 0], t0):]
        width = (SIZE - 2 * MARGIN - 10) // 2
        specs = (("F_VA", "F_ref", "N", 1, 2), ("|v|", "v_ref", "m/s", 3, 4))
        for k, (name, ref, unit, i, j) in enumerate(specs):
            box = self.pg.Rect(MARGIN + k * (width + 10), CHART_TOP, width, CHART_H)
            self._chart(c, box, h, t0, name, ref, unit, i, j, k == 1)

    def _chart(self, c, box, h, t0, name, ref, unit, i, j, speed) -> None:
        pg = self.pg
        pg.draw.rect(c, (255, 255, 255), box)
        pg.draw.rect(c, C["grid"], box, 1)
        x = box.left + 6
        for text, colour in ((name, C["scan"]), (" vs ", C["muted"]), (ref, C["text"]),
                             (f" [{unit}], last {CHART_WINDOW:g} s", C["muted"])):
            surf = self._text(self.font_small, text, colour)
            c.blit(surf, (x, box.top + 4))
            x += surf.get_width()
        vals = h[:, [i, j]]
        if speed:
            lo, hi = 0.0, max(SPEED_MIN_TOP, 1.15 * float(vals.max()))
        else:
            lo, hi = float(vals.min()), float(vals.max())
            mid, span = 0.5 * (lo + hi), max(FORCE_MIN_SPAN, 1.15 * (hi - lo))
            lo, hi = mid - 0.5 * span, mid + 0.5 * span
        fmt = "{:.2f}" if speed else "{:.1f}"
        label_w = 38
        plot = pg.Rect(box.left + label_w, box.top + 20, box.width - label_w - 6, box.height - 26)
        for v, y in ((hi, plot.top), (lo, plot.bottom)):
            surf = self._text(self.font_small, fmt.format(v), C["muted"])
            c.blit(surf, (plot.left - 4 - surf.get_width(), y - surf.get_height() // 2))
            pg.draw.line(c, C["grid"], (plot.left, y), (plot.right, y))
        if len(h) < 2:
            return
        stride = max(1, len(h) // plot.width)
        hs = h[::stride]
        xs = plot.left + (hs[:, 0] - t0) / CHART_WINDOW * plot.width
        for col, colour, lw in ((j, C["text"], 1), (i, C["scan"], 2)):
            ys = plot.bottom - (hs[:, col] - lo) / (hi - lo) * plot.height
            pg.draw.lines(c, colour, False, np.column_stack([xs, ys]).tolist(), lw)

    def _text(self, font, text: str, colour) -> object:
        key = (id(font), text, colour)
        s = self._text_cache.get(key)
        if s is None:
            if len(self._text_cache) > 512:
                self._text_cache.clear()
            s = self._text_cache[key] = font.render(text, True, colour)
        return s

    def _draw_info(self, c) -> None:
        pg, env = self.pg, self.env
        box = pg.Rect(MARGIN, INFO_TOP, SIZE - 2 * MARGIN, INFO_H)
        pg.draw.rect(c, C["info_bg"], box, border_radius=6)
        world, task = env.world, env.task
        if world is None:
            rows = [("state", "call reset() first")]
            cols = [rows, []]
        else:
            f, f_ref = float(world.edf.force), float(env.f_ref)
            thr = float(world.edf.throttle)
            v, v_ref = float(world.robot.forward_speed()), float(task.v_ref[task.idx])
            kind = KIND_NAMES[int(task.kind[task.idx])]
            label = str(task.labels[task.idx])
            seg = kind if label == kind else f"{kind} ({label})"
            t_end = task.n * float(task.trajectory.ts)
            lifted = sum(_lifted(world))
            cols = [
                [("surface", self._surface_text()),
                 ("F_VA / F_ref", f"{f:5.1f} / {f_ref:4.1f} N"),
                 ("throttle", f"{100 * thr:4.1f} %"),
                 ("tether pull", f"{world.tether.magnitude:.2f} N" if env.scenario.tether != "none"
                  else "no tether")],
                [("speed", f"{v:.3f} m/s (ref {v_ref:.3f})"),
                 ("segment", seg),
                 ("time", f"{world.time:5.1f} s / {t_end:.0f} s"),
                 ("coverage", f"{100 * task.coverage:4.1f} %")],
            ]
            if lifted:
                warn = self._text(self.font, f"{lifted} wheel{'s' if lifted > 1 else ''} lifted",
                                  C["lifted"])
                c.blit(warn, (box.right - 8 - warn.get_width(), box.top + 8 + 3 * 25))
            # throttle bar beside its value
            bx, by = box.left + 10 + 102 + 62, box.top + 8 + 2 * 25 + 3
            pg.draw.rect(c, (255, 255, 255), (bx, by, 40, 10))
            pg.draw.rect(c, C["edf_hi"], (bx, by, round(40 * thr), 10))
            pg.draw.rect(c, C["muted"], (bx, by, 40, 10), 1)
        for ci, rows in enumerate(cols):
            x = box.left + 10 + ci * 300
            for ri, (name, value) in enumerate(rows):
                y = box.top + 8 + ri * 25
                c.blit(self._text(self.font, name, C["muted"]), (x, y))
                c.blit(self.font.render(value, True, C["text"]), (x + 102, y))

    def close(self) -> None:
        if self.mode == "human" and self.window is not None:
            self.pg.display.quit()
            self.window = None
