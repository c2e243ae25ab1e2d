"""Tether models (SPEC §4): the factory ``make_tether``; the interface is in ``tether_base``.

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

from vortex_env.config import TetherConfig
from vortex_env.physics.tether_base import (  # noqa: F401  (the interface, re-exported)
    G_NORMAL_EPS,
    TETHER_KINDS,
    NoTether,
    TetherBase,
    ceiling_normal_pull,
)
from vortex_env.physics.tether_chain import ChainTether
from vortex_env.physics.tether_lumped import LumpedTether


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
        return LumpedTether(cfg, anchor=anchor, length=float(length))
    return ChainTether(cfg, anchor=anchor, length=float(length))
