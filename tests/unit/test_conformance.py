"""granflow.testing: the built-in laws and drivers conform; deliberately broken ones are caught
by the check that names their flaw."""
import math

import attrs
import numpy as np
import pytest

from granflow.contact import Hertz, KuwabaraKono, Linear
from granflow.contact.base import ContactLaw, hertz_contact_time, parameter
from granflow.drive import Driver, Sine, Static, Tapping
from granflow.testing import CONTACT_LAW_CHECKS, DRIVER_CHECKS, ConformanceError, check_contact_law, check_driver
from tests.conftest import PAPER_MASS, PAPER_STIFFNESS

LINEAR_STIFFNESS = 1.0e4
"""Spring constant of the linear law, N/m."""


@pytest.mark.parametrize("law", [Hertz(PAPER_STIFFNESS), KuwabaraKono(PAPER_STIFFNESS, 0.0),
                                 KuwabaraKono(PAPER_STIFFNESS, 53.0), Linear(LINEAR_STIFFNESS, 0.0),
                                 Linear(LINEAR_STIFFNESS, 0.2 * math.sqrt(LINEAR_STIFFNESS * PAPER_MASS))],
                         ids=repr)
def test_builtin_laws_conform(law):
    check_contact_law(law, mass=PAPER_MASS)


@pytest.mark.parametrize("driver", [Sine(100.0, rms_velocity=0.54), Sine(15.0, amplitude=1e-3, phase=1.0),
                                    Tapping(0.01, 0.1, peak_acceleration=49.05),
                                    Tapping(0.01, 0.011, shape="sine_fourth", amplitude=1e-3), Static()], ids=repr)
def test_builtin_drivers_conform(driver):
    check_driver(driver)


# Broken laws, one flaw each (module level: the numba check imports a law by its name).

class _HertzLike(ContactLaw):
    """Hertz energy and contact time for the broken laws below (K in N m^-3/2)."""

    @staticmethod
    def elastic_energy(overlap, stiffness):
        return 0.4 * stiffness * overlap * overlap * np.sqrt(overlap)

    def contact_time(self, effective_mass, velocity):
        return hertz_contact_time(self.stiffness, effective_mass, velocity)

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):  # pragma: no cover - each subclass has its own
        raise NotImplementedError


@attrs.frozen
class Attractive(_HertzLike):
    """Viscoelastic Hertz without the clip: pulls while the grains separate fast."""

    name = "attractive"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.sqrt(overlap) * (stiffness * overlap + 50.0 * overlap_rate)


@attrs.frozen
class Sticky(_HertzLike):
    """Pushes at zero overlap."""

    name = "sticky"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return stiffness * overlap * np.sqrt(overlap) + 1e-6


@attrs.frozen
class WrongEnergy(_HertzLike):
    """Hertz force with the energy of a δ^{3/2} force miscounted (1/2 instead of 2/5)."""

    name = "wrong_energy"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap * np.sqrt(overlap), 0.0)

    @staticmethod
    def elastic_energy(overlap, stiffness):
        return 0.5 * stiffness * overlap * overlap * np.sqrt(overlap)


@attrs.frozen
class NotElementwise(_HertzLike):
    """Couples the pairs of one call through the largest overlap."""

    name = "not_elementwise"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap * np.sqrt(np.max(overlap)), 0.0)


_EXPONENTS = {"hertz": 1.5}


@attrs.frozen
class UsesDict(_HertzLike):
    """Looks its exponent up in a module-level dict, which numba cannot type."""

    name = "uses_dict"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap ** _EXPONENTS["hertz"], 0.0)


class _Shape:
    exponent = 1.5


_SHAPE = _Shape()


@attrs.frozen
class UsesObject(_HertzLike):
    """Reads its exponent from a Python object, which numba cannot type."""

    name = "uses_object"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap**_SHAPE.exponent, 0.0)


@attrs.frozen
class Softening(ContactLaw):
    """F = k δ / (1 + (δ/δc)²), δc = 0.1 mm: weakens beyond δc; k in N/m."""

    name = "softening"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return stiffness * overlap / (1.0 + (overlap / 1e-4) ** 2)

    @staticmethod
    def elastic_energy(overlap, stiffness):
        return 0.5 * stiffness * 1e-8 * np.log1p((overlap / 1e-4) ** 2)

    def contact_time(self, effective_mass, velocity):
        return math.pi * math.sqrt(effective_mass / self.stiffness)


@attrs.frozen
class HiddenDamping(_HertzLike):
    """Dissipates through a fixed dashpot but declares no damping parameter."""

    name = "hidden_damping"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(np.sqrt(overlap) * (stiffness * overlap + 50.0 * overlap_rate), 0.0)


@attrs.define
class Mutable(_HertzLike):
    """A Hertz law that is not frozen."""

    name = "mutable"
    stiffness: float = parameter()

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap * np.sqrt(overlap), 0.0)


BROKEN_LAWS = [(Mutable, "fields"), (Sticky, "zero_force"), (NotElementwise, "elementwise"),
               (Attractive, "no_attraction"), (WrongEnergy, "elastic_energy"), (Softening, "extreme_overlap"),
               (UsesDict, "numba"), (UsesObject, "numba"), (HiddenDamping, "energy_conservation")]


@pytest.mark.parametrize("cls, check", BROKEN_LAWS, ids=[cls.__name__ for cls, _ in BROKEN_LAWS])
def test_broken_law_fails_the_check_naming_its_flaw(cls, check):
    if check == "numba":
        pytest.importorskip("numba")
    law = cls(LINEAR_STIFFNESS if cls is Softening else PAPER_STIFFNESS)
    with pytest.raises(ConformanceError, match=f"^{check}: ") as caught:
        check_contact_law(law, mass=PAPER_MASS)
    assert caught.value.check == check and check in CONTACT_LAW_CHECKS


def test_numba_failure_says_why():
    pytest.importorskip("numba")
    with pytest.raises(ConformanceError, match="UsesDict.normal_force does not compile .*_EXPONENTS"):
        check_contact_law(UsesDict(PAPER_STIFFNESS))


def test_law_defined_in_a_function_cannot_be_compiled_by_name():
    pytest.importorskip("numba")

    @attrs.frozen
    class Local(_HertzLike):
        name = "local"
        stiffness: float = parameter()

        @staticmethod
        def normal_force(overlap, overlap_rate, stiffness):
            return np.maximum(stiffness * overlap * np.sqrt(overlap), 0.0)

    with pytest.raises(ConformanceError, match="^numba: .*cannot be imported by name"):
        check_contact_law(Local(PAPER_STIFFNESS))
    check_contact_law(Local(PAPER_STIFFNESS), numba=False)


SINE = Sine(100.0, rms_velocity=0.54)


@attrs.frozen
class FlawedSine(Driver):
    """The paper's sine driver with one deliberate flaw, named by the check that must catch it."""

    name = "flawed_sine"
    flaw: str

    def motion(self, t):
        z, u, a = SINE.motion(t)
        return {"position_range": (z - SINE.a, u, a), "velocity": (z, -u, a), "acceleration": (z, u, -a),
                "motion": (z, u, np.nan * a)}.get(self.flaw, (z, u, a))

    @property
    def period(self):
        return {"properties": 0.0, "periodicity": 1.5 * SINE.period}.get(self.flaw, SINE.period)

    @property
    def stroke(self):
        return SINE.stroke

    @property
    def peak_velocity(self):
        return 2.0 * SINE.peak_velocity if self.flaw == "peak_velocity" else SINE.peak_velocity


@pytest.mark.parametrize("flaw", DRIVER_CHECKS)
def test_broken_driver_fails_the_check_naming_its_flaw(flaw):
    with pytest.raises(ConformanceError, match=f"^{flaw}: ") as caught:
        check_driver(FlawedSine(flaw))
    assert caught.value.check == flaw


@attrs.frozen
class Triangle(Driver):
    """A triangle wave of stroke 1 mm at 100 Hz: consistent z, u and a, but u jumps at the turns."""

    name = "triangle"

    def motion(self, t):
        phase = np.mod(np.asarray(t, dtype=float) * 100.0, 1.0)
        rising = phase < 0.5
        z = 1e-3 * np.where(rising, 2.0 * phase, 2.0 - 2.0 * phase)
        return z, np.where(rising, 0.2, -0.2), np.zeros_like(z)

    period = 0.01
    stroke = 1e-3
    peak_velocity = 0.2


def test_velocity_jumps_are_caught():
    with pytest.raises(ConformanceError, match="^acceleration: u_b jumps by 0.4"):
        check_driver(Triangle())
