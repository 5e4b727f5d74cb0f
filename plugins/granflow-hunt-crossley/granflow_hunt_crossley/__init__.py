"""granflow plugin: the Hunt–Crossley contact law ``hunt_crossley``."""
from granflow_hunt_crossley.law import HuntCrossley, restitution

__all__ = ["HuntCrossley", "restitution"]
