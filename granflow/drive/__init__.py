"""Base-motion drivers (components): sine (paper eq. 3), tapping and static."""
from granflow.drive.base import Driver
from granflow.drive.sine import Sine
from granflow.drive.static import Static
from granflow.drive.tapping import Tapping

BUILTIN_DRIVERS = (Sine, Tapping, Static)

__all__ = ["Driver", "Sine", "Tapping", "Static", "BUILTIN_DRIVERS"]
