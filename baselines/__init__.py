"""Reference policies: the paper's cascaded PI-PID controller (``PIDPolicy``)."""

from baselines.gains import ControllerConfig, LoopGains
from baselines.tracking import PIDPolicy, TrackingController

__all__ = ["PIDPolicy", "TrackingController", "ControllerConfig", "LoopGains"]
