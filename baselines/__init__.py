"""Reference policies: the paper's cascaded PI-PID controller (``PIDPolicy``) and a pursuit
controller that turns in place at full speed (``PursuitPolicy``, not the paper's)."""

from baselines.gains import ControllerConfig, LoopGains
from baselines.pursuit import PIDPursuitPolicy, PursuitConfig, PursuitPolicy, pursuit_action
from baselines.tracking import PIDPolicy, TrackingController

__all__ = ["PIDPolicy", "TrackingController", "ControllerConfig", "LoopGains", "PursuitPolicy",
           "PursuitConfig", "pursuit_action", "PIDPursuitPolicy"]
