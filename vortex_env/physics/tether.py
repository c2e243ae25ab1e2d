"""Tether models (SPEC §4). ``NoTether`` here; the lumped and chain models follow the same interface.

A tether model is driven by the :class:`~vortex_env.physics.world.World` once per physics step:
``update(world, dt)`` computes and applies its force on the robot and sets

* ``pull`` -- in-plane force on the robot, world frame [N] (x, y);
* ``normal_pull`` -- force pulling the robot away from the surface [N] (reduces the normal force);
* ``point`` -- attachment point on the robot, world frame [m].
"""

from __future__ import annotations

import math


class NoTether:
    """No cable: zero force, for ``tether="none"``."""

    name = "none"

    def __init__(self) -> None:
        self.pull = (0.0, 0.0)  # in-plane pull on the robot, world frame [N]
        self.normal_pull = 0.0  # pull away from the surface [N]
        self.extension = 0.0  # stretch beyond the cable length [m]

    def reset(self, world) -> None:  # noqa: ANN001 - World, avoided import cycle
        """Nothing to set up."""

    def update(self, world, dt: float) -> None:  # noqa: ANN001
        """No force."""

    @property
    def magnitude(self) -> float:
        """Magnitude of the tether's pull on the robot [N]."""
        return math.sqrt(self.pull[0] ** 2 + self.pull[1] ** 2 + self.normal_pull**2)
