"""The tether interface (SPEC §4): :class:`TetherBase`, :class:`NoTether` and the helpers the
models share. The models and the factory ``make_tether`` are in :mod:`vortex_env.physics.tether`;
this module imports none of them, so ``World`` and each model can import it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from vortex_env.config import TetherConfig

if TYPE_CHECKING:  # type hints only
    from vortex_env.physics.world import World

#: the allowed values of the ``tether`` option (here, not beside the models: the scenarios and
#: the controllers read it without importing pymunk)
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
