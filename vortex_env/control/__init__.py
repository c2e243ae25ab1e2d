"""Controller building blocks shared by the env's onboard adhesion loop and ``baselines``.

Pure Python: no pymunk, no gymnasium.
"""

from vortex_env.control.adhesion import AdhesionController
from vortex_env.control.pid import PID

__all__ = ["PID", "AdhesionController"]
