"""Tether models (SPEC §4): the interface, ``NoTether`` and the factory ``make_tether``.

A tether model is driven by the :class:`~vortex_env.physics.world.World` once per physics step
(before ``space.step``): ``update(world, dt)`` computes its force on the robot and sets

* ``pull`` -- in-plane force on the robot, world (surface) frame [N], ``(x, y)``;
* ``normal_pull`` -- force pulling the robot away from the surface [N] (reduces the normal force);
* ``point`` -- attachment point on the robot, world frame [m]:
  ``robot.body.local_to_world((cfg.attach_x, 0))``;
* ``extension`` -- how far the cable is stretched beyond its length [m] (0 while slack);
* ``twist`` -- accumulated net yaw of the robot since ``reset`` [rad] (the cable's twist).

``magnitude`` is the size of the whole pull, in-plane and normal [N]. ``reset(world)`` is called by
``World.reset`` after the robot has been placed. A model whose force already acts through pymunk
joints (the chain) sets the class attribute ``applies_force = False``: the World then uses ``pull``
for the wheel-load transfer only and does not apply it a second time.

The models:

* ``"none"`` -- :class:`NoTether`, no cable;
* ``"lumped"`` -- :class:`~vortex_env.physics.tether_lumped.LumpedTether`, the default: catenary
  weight share, Coulomb drag of the lying cable and a stiff damped spring when taut, as one force;
* ``"chain"`` -- :class:`~vortex_env.physics.tether_chain.ChainTether`, the cable as a chain of
  pymunk bodies (drapes around obstacles; 2-3 times the cost of the lumped model per step).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from vortex_env.config import TetherConfig

if TYPE_CHECKING:  # type hints only: avoids an import cycle with world.py
    from vortex_env.physics.world import World

#: the allowed values of the ``tether`` option
TETHER_KINDS = ("none", "lumped", "chain")

#: a normal gravity part ``|g cos(alpha)|`` below this counts as a wall (cos(pi/2) is 6e-17, not 0):
#: no cable pressed on the surface, none hanging off it [m/s^2]
G_NORMAL_EPS = 1e-9


class TetherBase:
    """State and readings common to every tether model (see the module docstring)."""

    name = "base"
    applies_force = True  # False: the pull already acts through pymunk joints

    def __init__(self) -> None:
        self.pull = (0.0, 0.0)  # in-plane pull on the robot, world frame [N]
        self.normal_pull = 0.0  # pull away from the surface [N]
        self.point = (0.0, 0.0)  # attachment point on the robot, world frame [m]
        self.extension = 0.0  # stretch beyond the cable length [m]
        self._body = None  # the robot chassis (pymunk Body), set at reset
        self._yaw0 = 0.0  # robot yaw at reset [rad]

    def reset(self, world: World) -> None:
        """Forget the last force; start counting twist from the robot's current yaw."""
        self.pull = (0.0, 0.0)
        self.extension = 0.0
        self._body = world.robot.body
        self._yaw0 = self._body.angle

    def update(self, world: World, dt: float) -> None:
        """Compute this step's force (here: none); ``dt`` is the physics step [s]."""

    @property
    def twist(self) -> float:
        """Accumulated net yaw of the robot since ``reset`` [rad]: how far the cable is twisted."""
        return self._body.angle - self._yaw0 if self._body is not None else 0.0

    @property
    def magnitude(self) -> float:
        """Magnitude of the tether's pull on the robot, in-plane and normal [N]."""
        return math.sqrt(self.pull[0] ** 2 + self.pull[1] ** 2 + self.normal_pull**2)


class NoTether(TetherBase):
    """No cable: zero force, for ``tether="none"``."""

    name = "none"

    def reset(self, world: World) -> None:
        """Only the attachment-independent state: no cable, no point of its own."""
        super().reset(world)
        p = world.robot.body.position
        self.point = (p.x, p.y)

    def update(self, world: World, dt: float) -> None:
        """No force (``dt``, the physics step [s], is unused)."""


def ceiling_normal_pull(cfg: TetherConfig, g_normal: float) -> float:
    """Pull away from a downward-facing surface by the cable hanging off the robot [N].

    On a surface facing down (``g cos(alpha) < 0``) the cable cannot lie on the panel: a length
    ``ceiling_sag`` [m] of it hangs off the attachment point, and its weight
    ``lambda |g cos(alpha)| ceiling_sag`` pulls the robot off the surface. 0 elsewhere.
    """
    if g_normal > -G_NORMAL_EPS:
        return 0.0
    return cfg.mass_per_length * -g_normal * cfg.ceiling_sag


def make_tether(kind: str, cfg: TetherConfig, *, anchor: tuple[float, float], length: float
                ) -> TetherBase:
    """The tether model ``kind`` (one of :data:`TETHER_KINDS`) with a resolved anchor and length.

    Args:
        kind: ``"none"``, ``"lumped"`` or ``"chain"``.
        cfg: the tether parameters (its ``anchor``/``length`` fields are ignored here: the caller
            resolves them, since ``None`` there means "let the env choose").
        anchor: the fixed anchor point, surface coordinates [m].
        length: the cable length [m], > 0.
    """
    if kind not in TETHER_KINDS:
        raise ValueError(f"tether={kind!r} is not allowed; choose one of {list(TETHER_KINDS)}")
    if kind == "none":
        return NoTether()
    if len(anchor) != 2 or not all(math.isfinite(float(c)) for c in anchor):
        raise ValueError(f"tether anchor={anchor!r} must be a finite (x, y) pair [m]")
    if not (math.isfinite(float(length)) and float(length) > 0.0):
        raise ValueError(f"tether length={length!r} must be a positive number [m]")
    anchor = (float(anchor[0]), float(anchor[1]))
    if kind == "lumped":
        from vortex_env.physics.tether_lumped import LumpedTether  # lazy: it imports this module

        return LumpedTether(cfg, anchor=anchor, length=float(length))
    from vortex_env.physics.tether_chain import ChainTether

    return ChainTether(cfg, anchor=anchor, length=float(length))
