"""A train of separated taps: the base rests at 0 and rises and falls in a smooth bump of
``tap_duration`` once every ``interval``.

Shapes, on s = (t mod interval) / tap_duration ∈ [0, 1), normalised to a peak of 1:
``raised_cosine`` (1 − cos 2πs)/2 (velocity continuous), ``sine_fourth`` sin⁴(πs) (velocity and
acceleration continuous). Give ``amplitude`` (m) or ``peak_acceleration`` (m/s²), not both.
"""
import math

import attrs
import numpy as np

from granflow.contact.base import positive_finite
from granflow.drive.base import Driver
from granflow.drive.sine import _finite_or_none
from granflow.errors import ConfigError


def _raised_cosine(s):
    w = 2.0 * math.pi
    return 0.5 * (1.0 - np.cos(w * s)), 0.5 * w * np.sin(w * s), 0.5 * w * w * np.cos(w * s)


def _sine_fourth(s):
    w = math.pi
    sn, cs = np.sin(w * s), np.cos(w * s)
    return sn**4, 4.0 * w * sn**3 * cs, 4.0 * w * w * (3.0 * sn**2 * cs**2 - sn**4)


SHAPES = {"raised_cosine": (_raised_cosine, 2.0 * math.pi**2, math.pi),
          "sine_fourth": (_sine_fourth, 4.0 * math.pi**2 * 1.0, 1.5 * math.sqrt(3.0) * math.pi / 2.0)}
"""shape: (function of s -> (f, f', f''), max |f''|, max |f'|) on s ∈ [0, 1]."""


@attrs.frozen
class Tapping(Driver):
    """Separated taps; ``tap_duration`` and ``interval`` in s, ``interval`` > ``tap_duration``."""

    name = "tapping"
    tap_duration: float = attrs.field(validator=positive_finite)
    interval: float = attrs.field(validator=positive_finite)
    shape: str = attrs.field(default="raised_cosine")
    amplitude: float = attrs.field(default=None, validator=_finite_or_none)
    peak_acceleration: float = attrs.field(default=None, validator=_finite_or_none)

    def __attrs_post_init__(self):
        if self.shape not in SHAPES:
            raise ConfigError("shape", f"unknown tap shape {self.shape!r} (known: {', '.join(sorted(SHAPES))})")
        if (self.amplitude is None) == (self.peak_acceleration is None):
            raise ConfigError("", "give exactly one of amplitude and peak_acceleration")
        if self.interval <= self.tap_duration:
            raise ConfigError("interval", f"must exceed tap_duration ({self.tap_duration}), got {self.interval}")

    @property
    def height(self):
        """Tap height in m."""
        if self.amplitude is not None:
            return float(self.amplitude)
        return self.peak_acceleration * self.tap_duration**2 / SHAPES[self.shape][1]

    @property
    def period(self):
        return self.interval

    @property
    def stroke(self):
        return self.height

    @property
    def peak_velocity(self):
        return self.height * SHAPES[self.shape][2] / self.tap_duration

    def motion(self, t):
        s = np.mod(np.asarray(t, dtype=float), self.interval) / self.tap_duration
        inside = s < 1.0
        f, df, ddf = SHAPES[self.shape][0](np.where(inside, s, 0.0))
        h, d = self.height, self.tap_duration
        return (np.where(inside, h * f, 0.0), np.where(inside, h * df / d, 0.0),
                np.where(inside, h * ddf / d**2, 0.0))

    def summary(self):
        return {"tap_height": (self.height, "m", "tap height"),
                "tap_peak_acceleration": (self.height * SHAPES[self.shape][1] / self.tap_duration**2,
                                          "m s-2", "peak base acceleration of a tap")}
