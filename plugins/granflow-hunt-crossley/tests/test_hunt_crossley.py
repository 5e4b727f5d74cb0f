"""The Hunt–Crossley law: restitution against its closed forms, calibration, conformance, YAML."""
from pathlib import Path

import pytest

import granflow
from granflow.errors import ConfigError
from granflow.registry import get_registry
from granflow.testing import check_contact_law
from granflow_hunt_crossley import HuntCrossley, restitution

STIFFNESS = 1.47e7
"""The paper's Hertz stiffness, N m^-3/2."""
MASS = 6.74e-6
"""The paper's grain mass, kg."""
PAPER_RESTITUTIONS = {"grain_grain": (0.68, MASS / 2), "grain_wall": (0.74, MASS), "grain_base": (0.71, MASS)}
"""The paper's restitutions at 0.54 m/s and each pair type's effective mass (kg)."""
CONFIGS = Path(__file__).resolve().parents[3] / "configs"


@pytest.mark.parametrize("alpha_v", [1e-3, 3e-3, 1e-2])
def test_small_damping_restitution_is_one_minus_alpha_v(alpha_v):
    velocity = 0.54
    law = HuntCrossley(STIFFNESS, alpha_v / velocity)
    dt = law.contact_time(MASS, velocity) / 400  # the integration error must stay below (alpha v)^2
    e = granflow.impact(law, velocity, MASS, dt=dt).restitution
    # (1 - e) / (alpha v) = 1 - alpha v + O((alpha v)^2): the constant of e = 1 - alpha v is 1
    assert (1 - e) / alpha_v == pytest.approx(1 - alpha_v, abs=2 * alpha_v**2 + 1e-4)


@pytest.mark.parametrize("alpha_v", [0.05, 0.3, 1.0, 3.0])
@pytest.mark.parametrize("stiffness, mass", [(STIFFNESS, MASS), (STIFFNESS, MASS / 2), (1e6, 1e-3)])
def test_restitution_follows_exact_relation_whatever_the_stiffness_and_mass(alpha_v, stiffness, mass):
    velocity = 0.54
    e = granflow.impact(HuntCrossley(stiffness, alpha_v / velocity), velocity, mass).restitution
    assert e == pytest.approx(restitution(alpha_v / velocity, velocity), abs=3e-4)


def test_exact_relation_limits():
    assert restitution(0.0, 1.0) == 1.0
    for alpha_v in (1e-3, 1e-2):
        assert restitution(alpha_v, 1.0) == pytest.approx(1 - alpha_v + alpha_v**2, abs=2 * alpha_v**3)
    for alpha_v in (1e2, 1e6):
        assert restitution(alpha_v, 1.0) == pytest.approx(2 / (3 * alpha_v), rel=1e-2)


def test_calibration_reproduces_paper_restitutions():
    for e, mass in PAPER_RESTITUTIONS.values():
        alpha = granflow.calibrate("hunt_crossley", e, 0.54, mass, stiffness=STIFFNESS)
        assert granflow.impact(HuntCrossley(STIFFNESS, alpha), 0.54, mass).restitution == pytest.approx(e, abs=1e-6)
        assert restitution(alpha, 0.54) == pytest.approx(e, abs=3e-4)


@pytest.mark.parametrize("alpha", [0.0, 0.6, 20.0])
def test_conformance(alpha):
    check_contact_law(HuntCrossley(STIFFNESS, alpha))


def test_registered_from_the_entry_point_with_its_package_name():
    [component] = [c for c in get_registry().components("contact_law") if c.name == "hunt_crossley"]
    assert component.cls is HuntCrossley and component.source == "granflow-hunt-crossley"


def test_yaml_calibrates_alpha_for_every_pair_type():
    overrides = [f"contacts.{pair}={{type: hunt_crossley, stiffness: {STIFFNESS}, restitution: {e}, "
                 f"reference_velocity: 0.54}}" for pair, (e, _) in PAPER_RESTITUTIONS.items()]
    config = granflow.load_config(CONFIGS / "sheikh2015.yaml", overrides)
    for pair, (e, _) in PAPER_RESTITUTIONS.items():
        law = config.contacts[pair].law
        assert isinstance(law, HuntCrossley) and restitution(law.alpha, 0.54) == pytest.approx(e, abs=3e-4)


def test_paper_bed_runs_with_hunt_crossley_on_every_pair_type(tmp_path):
    """The 40-grain bed, long enough for the grains to fall onto the base (~0.05-0.1 s)."""
    import importlib.util

    from granflow.simulation import Simulation

    overrides = [f"contacts.{pair}={{type: hunt_crossley, stiffness: {STIFFNESS}, restitution: {e}, "
                 f"reference_velocity: 0.54}}" for pair, (e, _) in PAPER_RESTITUTIONS.items()]
    config = granflow.load_config(CONFIGS / "sheikh2015.yaml", overrides + [
        "run.settle=0.05", "run.duration=0.05", "diagnostics=[{type: heat_flux}]"])
    assert config.grains.count == 40
    assert all(isinstance(config.contacts[pair].law, HuntCrossley) for pair in PAPER_RESTITUTIONS)
    simulation = Simulation(config)
    summary = simulation.run(output=tmp_path / "bed.nc", progress=False)
    # the compiled kernel, specialised to the plugin's law (no fallback to numpy)
    assert simulation.backend == ("numba" if importlib.util.find_spec("numba") else "numpy")
    assert summary["grain_base_collisions"] > 0 and summary["total_base_work"] > 0
    assert summary["mean_heat_flux"] > 0 and summary["total_dissipated_energy"] > 0
    assert abs(summary["energy_balance_residual"]) < 1e-2


@pytest.mark.parametrize("value, message", [(-1.0, "must be >= 0"), ("soft", "must be a number")])
def test_bad_alpha_names_the_key(value, message):
    with pytest.raises(ConfigError, match=rf"^contacts.grain_grain.alpha: {message}"):
        granflow.load_config(CONFIGS / "sheikh2015.yaml", [
            f"contacts.grain_grain={{type: hunt_crossley, stiffness: 1.47e7, alpha: {value!r}, "
            "reference_velocity: 0.54}"])
