"""The driver component: the base's vertical motion z_b(t), given analytically.

A driver is a frozen attrs class whose fields are its YAML parameters. ``motion(t)`` returns
the base position (m), velocity (m/s) and acceleration (m/s²) at time t (s); t may be an array.
``period`` is the repeat time in s (used for phases and cycle counts); ``peak_velocity`` in m/s
sets the scale for checks and time-step hints; ``stroke`` is the highest base position in m (the
base never rises above it), used to place grains above the base.
"""
from typing import ClassVar


class Driver:
    """Base class of base-motion drivers."""

    name: ClassVar[str]

    def motion(self, t):  # pragma: no cover - abstract
        """(z_b, u_b, a_b) at time(s) t."""
        raise NotImplementedError

    @property
    def period(self):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def stroke(self):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def peak_velocity(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def phase(self, t):
        """Base phase in [0, 2π) at time(s) t, 0 at the start of each period."""
        import numpy as np

        return 2.0 * np.pi * np.mod(t, self.period) / self.period

    def summary(self):
        """Derived quantities worth writing to the output (name -> (value, units, long_name))."""
        return {}
