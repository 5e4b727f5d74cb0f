"""The reserved geometry names of the contact-law contract (``effective_radius``,
``effective_mass``): declared after (overlap, overlap_rate), never parameters or fields, passed by
the helpers and by ``granflow.contact.impact.contact_time`` only to the laws that declare them."""
import math

import attrs
import numpy as np
import pytest

import granflow
from granflow.contact import ContactLaw, Hertz, KuwabaraKono, Linear
from granflow.contact.base import GEOMETRY_NAMES, hertz_contact_time, nonnegative_finite, parameter
from granflow.contact.impact import contact_time
from granflow.contact.material import HertzMaterial
from granflow.errors import ConfigError
from granflow.testing import ConformanceError, check_contact_law
from tests.conftest import PAPER_MASS, PAPER_STIFFNESS

OMEGA = 2.0e4
"""Angular frequency of the mass-scaled spring, rad/s."""


@attrs.frozen
class MassScaled(ContactLaw):
    """F = m_eff ω² δ (ω in rad/s): the same contact time π/ω for every pair of grains."""

    name = "mass_scaled"
    omega: float = parameter(doc="angular frequency, rad/s")

    @staticmethod
    def normal_force(overlap, overlap_rate, effective_mass, omega):
        return np.maximum(effective_mass * omega * omega * overlap, 0.0)

    @staticmethod
    def elastic_energy(overlap, effective_mass, omega):
        return 0.5 * effective_mass * omega * omega * overlap * overlap

    def contact_time(self, effective_mass, velocity):
        return math.pi / self.omega


@attrs.frozen
class SizeScaled(ContactLaw):
    """Both geometry names: F = (4/3) E* √R_eff δ^{3/2} + c m_eff δ^{1/2} dδ/dt, clipped."""

    name = "size_scaled"
    damping_parameter = "rate"
    modulus: float = parameter(doc="E*, Pa")
    rate: float = parameter(validator=nonnegative_finite, doc="c, s^-1 m^-1/2")

    @staticmethod
    def normal_force(overlap, overlap_rate, effective_radius, effective_mass, modulus, rate):
        root = np.sqrt(overlap)
        return np.maximum(root * (4.0 / 3.0 * modulus * np.sqrt(effective_radius) * overlap
                                  + rate * effective_mass * overlap_rate), 0.0)

    @staticmethod
    def elastic_energy(overlap, effective_radius, effective_mass, modulus, rate):
        return 8.0 / 15.0 * modulus * np.sqrt(effective_radius) * overlap * overlap * np.sqrt(overlap)

    def contact_time(self, effective_mass, velocity, effective_radius):
        return hertz_contact_time(4.0 / 3.0 * self.modulus * math.sqrt(effective_radius), effective_mass, velocity)


def test_geometry_names_and_parameter_names():
    assert GEOMETRY_NAMES == ("effective_radius", "effective_mass")
    for law in (Hertz, KuwabaraKono, Linear):
        assert law.geometry_names() == ()
    assert (HertzMaterial.geometry_names(), HertzMaterial.parameter_names()) == (("effective_radius",),
                                                                                  ("effective_modulus",))
    assert (MassScaled.geometry_names(), MassScaled.parameter_names()) == (("effective_mass",), ("omega",))
    assert SizeScaled.geometry_names() == GEOMETRY_NAMES and SizeScaled.parameter_names() == ("modulus", "rate")
    assert SizeScaled(1e9, 2.0).parameters() == (1e9, 2.0)


def test_helpers_pass_the_declared_geometry():
    law = SizeScaled(1e9, 2.0)
    expected = law.normal_force(1e-6, 0.1, 1e-3, 1e-5, 1e9, 2.0)
    assert law.force(1e-6, 0.1, effective_radius=1e-3, effective_mass=1e-5) == expected
    assert law.energy(1e-6, 1e-3, 1e-5) == law.elastic_energy(1e-6, 1e-3, 1e-5, 1e9, 2.0)
    assert MassScaled(OMEGA).force(1e-6, 0.0, effective_radius=7.0, effective_mass=2e-5) == pytest.approx(
        2e-5 * OMEGA**2 * 1e-6)  # an undeclared R_eff is not passed
    assert Hertz(PAPER_STIFFNESS).force(1e-6, 0.0, 1e-3, 1e-5) == Hertz(PAPER_STIFFNESS).force(1e-6, 0.0)


@pytest.mark.parametrize("call, name", [
    (lambda: SizeScaled(1e9, 2.0).force(1e-6, 0.1, effective_mass=1e-5), "effective_radius"),
    (lambda: SizeScaled(1e9, 2.0).energy(1e-6, effective_radius=1e-3), "effective_mass"),
    (lambda: MassScaled(OMEGA).force(1e-6, 0.0, effective_radius=1e-3), "effective_mass"),
    (lambda: contact_time(HertzMaterial(1e9), 1e-5, 0.5), "effective_radius"),
])
def test_a_missing_declared_value_is_a_one_line_error_naming_it(call, name):
    with pytest.raises(ConfigError) as caught:
        call()
    assert caught.value.path == name and "\n" not in str(caught.value), str(caught.value)
    assert "per unit size" in str(caught.value)


def test_contact_time_passes_the_radius_only_to_laws_that_declare_it():
    assert contact_time(Hertz(PAPER_STIFFNESS), PAPER_MASS, 0.54, 2.3e-3) == hertz_contact_time(PAPER_STIFFNESS,
                                                                                                 PAPER_MASS, 0.54)
    assert contact_time(MassScaled(OMEGA), PAPER_MASS, 0.54, 2.3e-3) == math.pi / OMEGA
    law = SizeScaled(1e9, 0.0)
    assert contact_time(law, PAPER_MASS, 0.54, 1e-3) == law.contact_time(PAPER_MASS, 0.54, 1e-3)
    assert contact_time(law, PAPER_MASS, 0.54, 4e-3) < contact_time(law, PAPER_MASS, 0.54, 1e-3)


def test_impacts_of_laws_with_geometry():
    result = granflow.impact(MassScaled(OMEGA), 0.3, PAPER_MASS)
    assert result.contact_time == pytest.approx(math.pi / OMEGA, rel=5e-3)
    assert result.restitution == pytest.approx(1.0, abs=1e-3)
    rate = granflow.calibrate(SizeScaled(1e9, 0.0), 0.7, 0.5, PAPER_MASS, effective_radius=1e-3)
    damped = granflow.impact(SizeScaled(1e9, rate), 0.5, PAPER_MASS, effective_radius=1e-3)
    assert damped.restitution == pytest.approx(0.7, abs=1e-6)


@pytest.mark.parametrize("law", [MassScaled(OMEGA), SizeScaled(1e9, 0.0), SizeScaled(1e9, 3.0e3)], ids=repr)
def test_laws_with_geometry_conform(law):
    check_contact_law(law, mass=PAPER_MASS)


def _law_class(normal_force, elastic_energy, contact_time=None, **fields):
    """A ContactLaw subclass made of these functions (static) and attrs ``fields`` (created here:
    the TypeError of a bad signature is raised at class creation)."""
    namespace = {"name": "bad", "normal_force": staticmethod(normal_force), "elastic_energy": staticmethod(elastic_energy),
                 "contact_time": contact_time or (lambda self, effective_mass, velocity: 1e-4),
                 "__annotations__": {name: float for name in fields}, **fields}
    return attrs.frozen(type("Bad", (ContactLaw,), namespace))


@pytest.mark.parametrize("functions, fields, match", [
    ((lambda overlap, overlap_rate, stiffness, effective_radius: overlap,
      lambda overlap, stiffness, effective_radius: overlap), {}, "'effective_radius' is a reserved geometry name"),
    ((lambda overlap, overlap_rate, effective_mass, effective_radius, stiffness: overlap,
      lambda overlap, effective_mass, effective_radius, stiffness: overlap), {}, "in that order"),
    ((lambda overlap, overlap_rate, effective_radius, stiffness: overlap,
      lambda overlap, stiffness: overlap), {}, r"elastic_energy must take \(overlap, effective_radius, stiffness\)"),
    ((lambda overlap, overlap_rate, effective_mass, stiffness: overlap,
      lambda overlap, effective_radius, stiffness: overlap), {}, r"\(overlap, effective_mass, stiffness\)"),
    ((lambda overlap, overlap_rate, stiffness: overlap, lambda overlap, stiffness: overlap),
     {"effective_mass": 1.0}, "'effective_mass' is a reserved geometry name"),
    ((lambda overlap, overlap_rate, effective_radius, stiffness: overlap,
      lambda overlap, effective_radius, stiffness: overlap), {"effective_radius": 1.0}, "reserved geometry name"),
])
def test_reserved_name_misuse_is_a_type_error_at_class_creation(functions, fields, match):
    with pytest.raises(TypeError, match=match):
        _law_class(*functions, **{name: attrs.field(default=value) for name, value in fields.items()})


def test_contact_time_must_take_the_radius_exactly_when_declared():
    def force(overlap, overlap_rate, effective_radius, stiffness):
        return overlap

    def energy(overlap, effective_radius, stiffness):
        return overlap

    with pytest.raises(TypeError, match=r"contact_time must be \(self, effective_mass, velocity, effective_radius\)"):
        _law_class(force, energy)  # the two-argument contact_time
    _law_class(force, energy, lambda self, effective_mass, velocity, effective_radius: 1e-4)  # accepted
    with pytest.raises(TypeError, match="takes effective_radius, which normal_force does not declare"):
        _law_class(lambda overlap, overlap_rate, stiffness: overlap, lambda overlap, stiffness: overlap,
                   lambda self, effective_mass, velocity, effective_radius: 1e-4)


def test_conformance_names_the_geometry_in_a_field_mismatch():
    wrong_fields = _law_class(lambda overlap, overlap_rate, effective_radius, modulus: overlap,
                              lambda overlap, effective_radius, modulus: overlap,
                              lambda self, effective_mass, velocity, effective_radius: 1e-4, k=parameter(doc="E*, Pa"))
    with pytest.raises(ConformanceError, match=r"after \(overlap, overlap_rate, effective_radius\): \('modulus',\)"):
        check_contact_law(wrong_fields(1e9), numba=False)
