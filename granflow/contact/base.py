"""The contact-law component: the base class every normal-force law subclasses.

A contact law is a frozen attrs class whose fields are its parameters (they are the YAML keys of
a pair type, in SI units). It provides two *static, elementwise* functions written in the numpy
subset numba compiles, so one definition serves the numpy reference kernel and the compiled one:

``normal_force(overlap, overlap_rate, <parameters>)``
    the repulsive normal force in N for an overlap δ ≥ 0 in m and an overlap rate dδ/dt in m/s
    (positive while the bodies approach). It must never be negative: every law clips at zero
    (no attraction), so a contact ends when the *force* returns to zero; the bodies then move
    apart freely and the overlap reaches zero afterwards.
``elastic_energy(overlap, <parameters>)``
    the energy in J stored in the conservative part of the force at overlap δ, i.e. the integral
    of ``normal_force(δ', 0, ...)`` from 0 to δ. Used for energy accounting.

The parameter names after ``overlap``/``overlap_rate`` must equal the class's attrs fields, in the
same order. ``damping_parameter`` names the field that damping calibration adjusts (``None`` for a
law without damping). ``contact_time`` estimates the duration of a binary impact; ``dt: auto``
and the impact integrator base their time step on it.
"""
import inspect
from typing import ClassVar, Optional

import attrs
import numpy as np

from granflow.errors import ConfigError

HERTZ_TIME_FACTOR = 3.2181
"""t_c = 3.2181 (m_eff² / (K² v))^{1/5} for an elastic Hertz impact (dimensionless factor)."""


def hertz_contact_time(stiffness, effective_mass, velocity):
    """Elastic Hertz contact time in s for F = K δ^{3/2} (K in N m^-3/2, m in kg, v in m/s)."""
    return HERTZ_TIME_FACTOR * (effective_mass**2 / (stiffness**2 * velocity)) ** 0.2


class ContactLaw:
    """Base class of normal-force laws (see the module docstring for the contract)."""

    name: ClassVar[str]
    damping_parameter: ClassVar[Optional[str]] = None

    @staticmethod
    def normal_force(overlap, overlap_rate, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def elastic_energy(overlap, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError

    def contact_time(self, effective_mass, velocity):  # pragma: no cover - abstract
        """Estimated duration in s of a binary impact at ``velocity`` (m/s)."""
        raise NotImplementedError

    @classmethod
    def parameter_names(cls):
        """The law's parameter names (= YAML keys), in ``normal_force`` signature order."""
        return tuple(inspect.signature(cls.normal_force).parameters)[2:]

    def parameters(self):
        """The parameter values as a tuple of floats, in ``normal_force`` signature order."""
        return tuple(float(getattr(self, name)) for name in self.parameter_names())

    def force(self, overlap, overlap_rate):
        """``normal_force`` evaluated with this instance's parameters (numpy arrays or floats)."""
        return self.normal_force(overlap, overlap_rate, *self.parameters())

    def energy(self, overlap):
        """``elastic_energy`` evaluated with this instance's parameters."""
        return self.elastic_energy(overlap, *self.parameters())

    def with_parameters(self, **values):
        """A copy of this law with some parameters replaced."""
        return attrs.evolve(self, **values)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        names = tuple(inspect.signature(cls.normal_force).parameters)
        if names[:2] != ("overlap", "overlap_rate"):
            raise TypeError(f"{cls.__name__}.normal_force must start with (overlap, overlap_rate)")
        energy_names = tuple(inspect.signature(cls.elastic_energy).parameters)
        if energy_names[1:] != names[2:]:
            raise TypeError(f"{cls.__name__}.elastic_energy must take (overlap, {', '.join(names[2:])})")


def nonnegative_finite(instance, attribute, value):
    """attrs validator: a finite float ≥ 0."""
    _finite(attribute, value)
    if value < 0:
        raise ConfigError(attribute.name, f"must be >= 0, got {value!r}")


def positive_finite(instance, attribute, value):
    """attrs validator: a finite float > 0."""
    _finite(attribute, value)
    if value <= 0:
        raise ConfigError(attribute.name, f"must be > 0, got {value!r}")


def _finite(attribute, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(attribute.name, f"must be a number, got {value!r}")
    if not np.isfinite(value):
        raise ConfigError(attribute.name, f"must be finite, got {value!r}")


def parameter(validator=positive_finite, doc=""):
    """An attrs field for a contact-law parameter (a float, validated, documented with units)."""
    return attrs.field(converter=_to_float_if_number, validator=validator, metadata={"doc": doc})


def _to_float_if_number(value):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        return value  # left for the validator to reject with a message
    return float(value)
