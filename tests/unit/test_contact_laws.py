"""Contact laws against closed forms: Hertz, Kuwabara–Kono (Padé), linear spring–dashpot."""
import math

import pytest

import granflow
from granflow.contact import Hertz, KuwabaraKono, Linear
from granflow.contact.kuwabara_kono import pade_restitution
from granflow.contact.linear import linear_closed_form
from tests.conftest import PAPER_MASS, PAPER_STIFFNESS

PAPER_RESTITUTIONS = {"grain_grain": (0.68, PAPER_MASS / 2), "grain_wall": (0.74, PAPER_MASS),
                      "grain_base": (0.71, PAPER_MASS)}
"""The paper's restitution targets at v_b = 0.54 m/s and each pair type's effective mass (kg)."""
V_B = 0.54


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
@pytest.mark.parametrize("velocity", [0.05, 0.54, 2.0])
@pytest.mark.parametrize("mass", [PAPER_MASS, PAPER_MASS / 2])
def test_hertz_contact_time_and_restitution(integrator, velocity, mass):
    expected_time = 3.2181 * (mass**2 / (PAPER_STIFFNESS**2 * velocity)) ** 0.2
    expected_overlap = (5 * mass * velocity**2 / (4 * PAPER_STIFFNESS)) ** 0.4
    result = granflow.impact("hertz", velocity, mass, integrator=integrator, stiffness=PAPER_STIFFNESS)
    assert result.dt == pytest.approx(expected_time / 100, rel=1e-3)
    assert result.contact_time == pytest.approx(expected_time, rel=5e-3)
    assert result.restitution == pytest.approx(1.0, abs=1e-3)
    assert result.max_overlap == pytest.approx(expected_overlap, rel=1e-3)


@pytest.fixture(scope="module")
def paper_dampings():
    return {pair: granflow.calibrate("kuwabara_kono", e, V_B, mass, stiffness=PAPER_STIFFNESS)
            for pair, (e, mass) in PAPER_RESTITUTIONS.items()}


def test_calibration_reproduces_paper_restitutions(paper_dampings):
    for pair, (e, mass) in PAPER_RESTITUTIONS.items():
        law = KuwabaraKono(PAPER_STIFFNESS, paper_dampings[pair])
        assert granflow.impact(law, V_B, mass).restitution == pytest.approx(e, abs=1e-4)
    # PHYSICS.md: gamma near 53 (grain-grain), 53 (grain-wall), 61 (grain-base) N s m^-3/2
    assert [round(paper_dampings[p]) for p in PAPER_RESTITUTIONS] == [53, 53, 61]


@pytest.mark.parametrize("velocity", [0.02, 0.05, 0.1, 0.3, 0.54, 1.0, 2.0, 3.0])
def test_kuwabara_kono_follows_pade_form(paper_dampings, velocity):
    for pair, (_, mass) in PAPER_RESTITUTIONS.items():
        damping = paper_dampings[pair]
        measured = granflow.impact(KuwabaraKono(PAPER_STIFFNESS, damping), velocity, mass).restitution
        assert measured == pytest.approx(pade_restitution(velocity, damping, PAPER_STIFFNESS, mass), abs=3e-3)


def test_kuwabara_kono_restitution_falls_with_speed(paper_dampings):
    law = KuwabaraKono(PAPER_STIFFNESS, paper_dampings["grain_base"])
    speeds = [0.05, 0.5, 5.0]
    restitutions = [granflow.impact(law, v, PAPER_MASS).restitution for v in speeds]
    assert restitutions == sorted(restitutions, reverse=True)


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
@pytest.mark.parametrize("damping", [0.0, 0.02, 0.1])
def test_linear_matches_closed_form(integrator, damping):
    stiffness, mass = 1.0e4, PAPER_MASS  # N/m, kg
    damping_coefficient = damping * 2 * math.sqrt(stiffness * mass)  # η from the damping ratio
    t_c, e = linear_closed_form(stiffness, damping_coefficient, mass)
    result = granflow.impact(Linear(stiffness, damping_coefficient), 0.5, mass, integrator=integrator)
    assert result.contact_time == pytest.approx(t_c, rel=5e-3)
    assert result.restitution == pytest.approx(e, abs=1e-3)
    if damping == 0.0:
        assert t_c == pytest.approx(math.pi * math.sqrt(mass / stiffness)) and e == pytest.approx(1.0)


def test_linear_clipping_ends_contact_before_overlap_closes():
    stiffness, mass = 1.0e4, PAPER_MASS
    eta = 0.3 * 2 * math.sqrt(stiffness * mass)
    omega = math.sqrt(stiffness / mass - (eta / (2 * mass)) ** 2)
    t_c, e = linear_closed_form(stiffness, eta, mass)
    assert t_c < math.pi / omega  # force reaches zero before the overlap does
    assert e > math.exp(-eta / (2 * mass) * math.pi / omega)


def test_calibration_inverts_impact():
    damping = granflow.calibrate("linear", 0.5, 0.3, PAPER_MASS, stiffness=2.0e4)
    assert granflow.impact(Linear(2.0e4, damping), 0.3, PAPER_MASS).restitution == pytest.approx(0.5, abs=1e-6)


def test_laws_never_attract():
    import numpy as np

    overlap = np.linspace(0.0, 1e-5, 50)
    for law in (Hertz(PAPER_STIFFNESS), KuwabaraKono(PAPER_STIFFNESS, 60.0), Linear(1e4, 0.1)):
        assert (law.force(overlap, np.full(50, -10.0)) >= 0).all()
        assert law.force(np.zeros(1), np.zeros(1))[0] == 0.0


def test_parameter_names_are_yaml_keys():
    assert KuwabaraKono.parameter_names() == ("stiffness", "damping")
    assert Hertz.parameter_names() == ("stiffness",)
