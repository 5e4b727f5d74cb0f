"""The contact-law component: the base class every normal-force law subclasses.

A contact law is a frozen attrs class whose fields are its parameters (they are the YAML keys of
a pair type, in SI units). It provides two *static, elementwise* functions written in the numpy
subset numba compiles, so one definition serves the numpy reference kernel and the compiled one:

``normal_force(overlap, overlap_rate, [effective_radius], [effective_mass], <parameters>)``
    the repulsive normal force in N for an overlap δ ≥ 0 in m and an overlap rate dδ/dt in m/s
    (positive while the bodies approach). It must never be negative: every law clips at zero
    (no attraction), so a contact ends when the *force* returns to zero; the bodies then move
    apart freely and the overlap reaches zero afterwards.
``elastic_energy(overlap, [effective_radius], [effective_mass], <parameters>)``
    the energy in J stored in the conservative part of the force at overlap δ, i.e. the integral
    of ``normal_force(δ', 0, ...)`` from 0 to δ. Used for energy accounting.

Reserved geometry names (``GEOMETRY_NAMES``): a law written per unit size may declare
``effective_radius`` R_eff (m) and/or ``effective_mass`` m_eff (kg) as the first names after
``overlap, overlap_rate`` (in that order when both); ``elastic_energy`` must then declare the same
ones after ``overlap``. They are not parameters and not YAML keys: the caller fills them per
contact (R_eff = R_i R_j/(R_i + R_j) and m_eff = m_i m_j/(m_i + m_j) of the two grains, R_eff = r
and m_eff = m of the grain against a wall or the base). ``geometry_names()`` gives the names a
law declares; no parameter or field may be named like one.

The parameter names after the geometry names must equal the class's attrs fields, in the same
order. ``damping_parameter`` names the field that damping calibration adjusts (``None`` for a
law without damping). ``contact_time(self, effective_mass, velocity)`` estimates the duration in
s of a binary impact (m_eff in kg, v in m/s); a law that declares ``effective_radius`` takes it
too, ``contact_time(self, effective_mass, velocity, effective_radius)``. ``dt: auto`` and the
impact integrator base their time step on it; callers go through
``granflow.contact.impact.contact_time``, which passes R_eff only to the laws that declare it.
"""
import functools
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


GEOMETRY_NAMES = ("effective_radius", "effective_mass")
"""The reserved geometry names a law may declare after ``overlap, overlap_rate``, in this order:
R_eff in m and m_eff in kg, filled per contact (not parameters, not YAML keys)."""
_GEOMETRY_UNITS = {"effective_radius": "R_eff, m", "effective_mass": "m_eff, kg"}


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
        """Estimated duration in s of a binary impact at ``velocity`` (m/s); a law declaring
        ``effective_radius`` takes it as a third argument (m)."""
        raise NotImplementedError

    @classmethod
    def geometry_names(cls):
        """The reserved geometry names (``GEOMETRY_NAMES``) ``normal_force`` declares after
        (overlap, overlap_rate), in signature order: (), ("effective_radius",),
        ("effective_mass",) or both."""
        names = []
        for name in _argument_names(cls.normal_force)[2:]:
            if name not in GEOMETRY_NAMES:
                break
            names.append(name)
        return tuple(names)

    @classmethod
    def parameter_names(cls):
        """The law's parameter names (= YAML keys), in ``normal_force`` signature order (the
        geometry names excluded)."""
        return _argument_names(cls.normal_force)[2 + len(cls.geometry_names()):]

    def parameters(self):
        """The parameter values as a tuple of floats, in ``normal_force`` signature order."""
        return tuple(float(getattr(self, name)) for name in self.parameter_names())

    def geometry(self, effective_radius=None, effective_mass=None):
        """The values of the geometry names the law declares, in signature order (R_eff in m,
        m_eff in kg); a ConfigError naming a declared one that is None."""
        values = {"effective_radius": effective_radius, "effective_mass": effective_mass}
        for name in self.geometry_names():
            if values[name] is None:
                raise ConfigError(name, f"missing (contact law {getattr(self, 'name', type(self).__name__)!r} is "
                                        f"written per unit size: give the contact's {_GEOMETRY_UNITS[name]})")
        return tuple(values[name] for name in self.geometry_names())

    def arguments(self, effective_radius=None, effective_mass=None):
        """What follows ``overlap, overlap_rate`` in ``normal_force`` (and ``overlap`` in
        ``elastic_energy``): the declared geometry values, then the parameters."""
        return (*self.geometry(effective_radius, effective_mass), *self.parameters())

    def force(self, overlap, overlap_rate, effective_radius=None, effective_mass=None):
        """``normal_force`` in N with this instance's parameters (numpy arrays or floats) and the
        declared geometry: R_eff in m, m_eff in kg (needed only by a law that declares it)."""
        return self.normal_force(overlap, overlap_rate, *self.arguments(effective_radius, effective_mass))

    def energy(self, overlap, effective_radius=None, effective_mass=None):
        """``elastic_energy`` in J with this instance's parameters and the declared geometry."""
        return self.elastic_energy(overlap, *self.arguments(effective_radius, effective_mass))

    def with_parameters(self, **values):
        """A copy of this law with some parameters replaced."""
        return attrs.evolve(self, **values)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        names = _argument_names(cls.normal_force)
        if names[:2] != ("overlap", "overlap_rate"):
            raise TypeError(f"{cls.__name__}.normal_force must start with (overlap, overlap_rate)")
        _check_reserved_names(cls, names[2:])
        expected = (*cls.geometry_names(), *cls.parameter_names())
        if _argument_names(cls.elastic_energy)[1:] != expected:
            raise TypeError(f"{cls.__name__}.elastic_energy must take (overlap, {', '.join(expected)})")
        _check_contact_time(cls)


@functools.cache  # asked per grain-base interaction by collision_typing: inspect.signature costs ~0.1 ms
def _argument_names(function):
    """The names of a function's parameters, in signature order."""
    return tuple(inspect.signature(function).parameters)


def _check_reserved_names(cls, names):
    """TypeError unless the geometry names among ``names`` (``normal_force``'s after overlap,
    overlap_rate) lead, in ``GEOMETRY_NAMES`` order, and no parameter or field takes one."""
    declared = cls.geometry_names()
    if declared != tuple(name for name in GEOMETRY_NAMES if name in declared):
        raise TypeError(f"{cls.__name__}.normal_force must declare {', '.join(GEOMETRY_NAMES)} in that order")
    fields = [*inspect.get_annotations(cls), *(field.name for field in getattr(cls, "__attrs_attrs__", ()))]
    for name in (*names[len(declared):], *fields):
        if name in GEOMETRY_NAMES:
            raise TypeError(f"{cls.__name__}: {name!r} is a reserved geometry name ({_GEOMETRY_UNITS[name]}, filled "
                            f"per contact), not a parameter or field: declare it in normal_force right after "
                            f"(overlap, overlap_rate)")


def _check_contact_time(cls):
    """TypeError unless ``contact_time`` takes effective_radius exactly when the law declares it."""
    names = _argument_names(cls.contact_time)[1:]
    if "effective_radius" in cls.geometry_names():
        if names != ("effective_mass", "velocity", "effective_radius"):
            raise TypeError(f"{cls.__name__} declares effective_radius, so its contact_time must be "
                            f"(self, effective_mass, velocity, effective_radius), not (self, {', '.join(names)})")
    elif "effective_radius" in names:
        raise TypeError(f"{cls.__name__}.contact_time takes effective_radius, which normal_force does not declare "
                        f"(declare it right after (overlap, overlap_rate), or drop it from contact_time)")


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
