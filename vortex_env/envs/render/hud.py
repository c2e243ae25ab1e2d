"""The text around the panel view: the header, the colour legend and the text panel.

``Fonts`` holds pygame's fonts and a cache of rendered text surfaces; the header and the legend
go onto the background once per scenario, the text panel is drawn every frame.
"""

from __future__ import annotations

from vortex_env.envs.render.curved import header_text, info_text
from vortex_env.envs.render.layout import (
    FONT_HEADER,
    FONT_INFO,
    FONT_SMALL,
    HEADER_H,
    INFO_H,
    INFO_TOP,
    LEGEND_H,
    LEGEND_TOP,
    MARGIN,
    SIZE,
    TEXT_CACHE_MAX,
    C,
)
from vortex_env.envs.render.robot import lifted
from vortex_env.envs.task import KIND_NAMES


class Fonts:
    """pygame's default font in the header, text-panel and small-label sizes, and a cache of
    rendered text (the labels repeat from frame to frame)."""

    def __init__(self, pg) -> None:
        self.header = pg.font.Font(None, FONT_HEADER)
        self.info = pg.font.Font(None, FONT_INFO)
        self.small = pg.font.Font(None, FONT_SMALL)
        self._cache: dict[tuple, object] = {}

    def text(self, font, text: str, colour) -> object:
        """``font.render(text)``, cached."""
        key = (id(font), text, colour)
        s = self._cache.get(key)
        if s is None:
            if len(self._cache) > TEXT_CACHE_MAX:
                self._cache.clear()
            s = self._cache[key] = font.render(text, True, colour)
        return s

    def fit(self, text: str, width: int):
        """``text`` rendered in the header font, else the smaller fonts, else cut with '…'."""
        for font in (self.header, self.info, self.small):
            surf = font.render(text, True, C["text"])
            if surf.get_width() <= width:
                return surf
        while len(text) > 1 and surf.get_width() > width:
            text = text[:-1]
            surf = self.small.render(text.rstrip() + "…", True, C["text"])
        return surf


def scenario_name(env) -> str:
    """The preset's name, or the nearest preset's with the changed fields (the env keeps
    only the resolved ``ScenarioConfig``)."""
    from vortex_env.scenarios import SCENARIOS

    sc = env.scenario
    given = getattr(env, "scenario_name", None)
    if isinstance(given, str):
        return given
    best, best_diff = None, None
    for name, cfg in SCENARIOS.items():
        diff = [f for f in cfg.__dataclass_fields__ if getattr(cfg, f) != getattr(sc, f)]
        if best_diff is None or len(diff) < len(best_diff):
            best, best_diff = name, diff
    if not best_diff:
        return best
    def value(f: str) -> str:
        v = getattr(sc, f)
        if isinstance(v, bool) or isinstance(v, str):
            return f"{f}={v}"
        if isinstance(v, (int, float)):  # 30 and 30.0 alike
            return f"{f}={v:g}"
        return f  # tuples, obstacles: the name alone

    shown = ", ".join(value(f) for f in best_diff[:2])
    more = f" +{len(best_diff) - 2}" if len(best_diff) > 2 else ""
    return f"{best} ({shown}{more})"


def draw_header(fonts: Fonts, surf, env) -> None:
    """Scenario name (left, shrunk or cut to fit), surface and tether model (right)."""
    sc = env.scenario
    tether = {"none": "no tether", "lumped": "lumped tether", "chain": "chain tether"}.get(
        sc.tether, sc.tether)
    right = fonts.info.render(f"{header_text(env)}   ·   {tether}", True,
                              C["muted"])
    surf.blit(right, (SIZE - MARGIN - right.get_width(),
                      (HEADER_H - right.get_height()) // 2 + 2))
    title = fonts.fit(scenario_name(env), SIZE - 2 * MARGIN - right.get_width() - 16)
    surf.blit(title, (MARGIN, (HEADER_H - title.get_height()) // 2 + 2))


def draw_legend(pg, fonts: Fonts, surf) -> None:
    """The colour legend along the bottom of the frame."""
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
        text = fonts.small.render(label, True, C["muted"])
        surf.blit(text, (x + 20, y - text.get_height() // 2 + 1))
        x += 20 + text.get_width() + 12


def draw_info(pg, fonts: Fonts, c, env) -> None:
    """The text panel: surface, F_VA / F_ref, throttle (with a bar), tether pull; speed,
    segment, time, coverage; a warning when wheels are lifted."""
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
        ended = getattr(env, "_end_reason", None)
        if ended is not None:  # the last frame of an episode says how it ended
            seg = f"ENDED: {ended}"
        t_end = task.n * float(task.trajectory.ts)
        n_lifted = sum(lifted(world))
        cols = [
            [("surface", info_text(env)),
             ("F_VA / F_ref", f"{f:5.1f} / {f_ref:4.1f} N"),
             ("throttle", f"{100 * thr:4.1f} %"),
             ("tether pull", f"{world.tether.magnitude:.2f} N" if env.scenario.tether != "none"
              else "no tether")],
            [("speed", f"{v:.3f} m/s (ref {v_ref:.3f})"),
             ("segment", seg),
             ("time", f"{world.time:5.1f} s / {t_end:.0f} s"),
             ("coverage", f"{100 * task.coverage:4.1f} %")],
        ]
        if n_lifted:
            warn = fonts.text(fonts.info,
                              f"{n_lifted} wheel{'s' if n_lifted > 1 else ''} lifted",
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
            c.blit(fonts.text(fonts.info, name, C["muted"]), (x, y))
            c.blit(fonts.info.render(value, True, C["text"]), (x + 102, y))
