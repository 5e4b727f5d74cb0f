"""The material forms of Hertz and Kuwabara–Kono (K = (4/3) E* √R_eff) against closed forms, their
calibration at a given (m_eff, R_eff), and the mixing rule of E*."""
import json
import math

import pytest

import granflow
from granflow.cli import main
from granflow.contact import Hertz, KuwabaraKono
from granflow.contact.calibration import _cache_fields, calibrate_cached
from granflow.contact.kuwabara_kono import pade_restitution
from granflow.contact.material import HertzMaterial, KuwabaraKonoMaterial, effective_modulus
from granflow.errors import ConfigError
from granflow.testing import check_contact_law
from tests.conftest import PAPER_MASS, PAPER_STIFFNESS

SMALL, LARGE = (1.0e-3, 1100.0), (3.0e-3, 7800.0)
"""(radius in m, density in kg/m³) of the two unequal grains."""
NYLON, STEEL = (2.5e9, 0.40), (2.0e11, 0.29)
"""(Young's modulus in Pa, Poisson ratio) of their materials."""


def mass(radius, density):
    """Mass in kg of a sphere of ``radius`` (m) and ``density`` (kg/m³)."""
    return 4.0 / 3.0 * math.pi * radius**3 * density


M_EFF = 1.0 / (1.0 / mass(*SMALL) + 1.0 / mass(*LARGE))
R_EFF = 1.0 / (1.0 / SMALL[0] + 1.0 / LARGE[0])
E_STAR = 1.0 / ((1.0 - NYLON[1] ** 2) / NYLON[0] + (1.0 - STEEL[1] ** 2) / STEEL[0])
K_EFF = 4.0 / 3.0 * E_STAR * math.sqrt(R_EFF)


def hertz_time(stiffness, velocity):
    """t_c = 3.2181 (m_eff² / (K² v))^{1/5} in s of the two grains."""
    return 3.2181 * (M_EFF**2 / (stiffness**2 * velocity)) ** 0.2


@pytest.mark.parametrize("velocity", [0.1, 1.0])
def test_unequal_grains_k_form_contact_time(velocity):
    result = granflow.impact("hertz", velocity, M_EFF, stiffness=PAPER_STIFFNESS)
    assert result.contact_time == pytest.approx(hertz_time(PAPER_STIFFNESS, velocity), rel=5e-3)
    assert result.restitution == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("velocity", [0.1, 1.0])
def test_unequal_grains_material_form_contact_time(velocity):
    law = HertzMaterial(effective_modulus(*NYLON, *STEEL))
    result = granflow.impact(law, velocity, M_EFF, effective_radius=R_EFF)
    assert result.contact_time == pytest.approx(hertz_time(K_EFF, velocity), rel=5e-3)
    assert result.restitution == pytest.approx(1.0, abs=1e-3)
    assert law.contact_time(M_EFF, velocity, R_EFF) == pytest.approx(hertz_time(K_EFF, velocity), rel=1e-12)
    assert result == granflow.impact(Hertz(K_EFF), velocity, M_EFF)  # the K form at this R_eff, step for step


def test_material_forms_are_the_k_forms_at_their_radius():
    hertz, kk = HertzMaterial(E_STAR), KuwabaraKonoMaterial(E_STAR, 2e-6)
    assert isinstance(hertz.k_form(R_EFF), Hertz) and hertz.k_form(R_EFF).stiffness == pytest.approx(K_EFF, rel=1e-14)
    equivalent = kk.k_form(R_EFF)
    assert isinstance(equivalent, KuwabaraKono) and (equivalent.stiffness, equivalent.damping) == pytest.approx(
        (K_EFF, 1.5 * 2e-6 * K_EFF), rel=1e-14)
    assert kk.force(1e-6, 0.3, effective_radius=R_EFF) == pytest.approx(
        K_EFF * 1e-6**1.5 + 1.5 * 2e-6 * K_EFF * 1e-6**0.5 * 0.3, rel=1e-12)
    assert kk.energy(1e-6, effective_radius=R_EFF) == pytest.approx(0.4 * K_EFF * 1e-6**2.5, rel=1e-12)
    assert kk.force(1e-6, -1.0, effective_radius=R_EFF) == 0.0  # clipped: no attraction


@pytest.fixture(scope="module")
def dissipation_time():
    """A calibrated to e = 0.8 at 0.5 m/s for the two grains, s."""
    return granflow.calibrate("kuwabara_kono_material", 0.8, 0.5, M_EFF, effective_radius=R_EFF,
                              effective_modulus=E_STAR)


@pytest.mark.parametrize("velocity", [0.05, 0.5, 2.0])
def test_kuwabara_kono_material_follows_pade_form(dissipation_time, velocity):
    law = KuwabaraKonoMaterial(E_STAR, dissipation_time)
    measured = granflow.impact(law, velocity, M_EFF, effective_radius=R_EFF).restitution
    expected = pade_restitution(velocity, 1.5 * dissipation_time * K_EFF, K_EFF, M_EFF)
    assert measured == pytest.approx(expected, abs=3e-3)  # the tolerance of the K form's Padé test
    assert law.pade_restitution(velocity, M_EFF, R_EFF) == pytest.approx(expected, rel=1e-12)


def test_calibration_reproduces_restitution_and_depends_on_radius(dissipation_time):
    law = KuwabaraKonoMaterial(E_STAR, dissipation_time)
    assert granflow.impact(law, 0.5, M_EFF, effective_radius=R_EFF).restitution == pytest.approx(0.8, abs=1e-6)
    larger = granflow.calibrate("kuwabara_kono_material", 0.8, 0.5, M_EFF, effective_radius=2 * R_EFF,
                                effective_modulus=E_STAR)
    # e depends on (γ/K)(K/m_eff)^{2/5} v^{1/5} = (3/2) A (K/m_eff)^{2/5} v^{1/5} only, K ∝ √R_eff: A ∝ R_eff^{-1/5}
    assert larger / dissipation_time == pytest.approx(2.0**-0.2, rel=1e-5)


def test_calibration_cache_key_names_the_radius_only_for_laws_that_declare_it(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANFLOW_CACHE_DIR", str(tmp_path))
    probe = KuwabaraKonoMaterial(E_STAR, 0.0)
    key, other_key = (_cache_fields(probe, 0.8, 0.5, M_EFF, r) for r in (R_EFF, 2 * R_EFF))
    assert key["effective_radius"] == repr(R_EFF) and key != other_key
    paper = KuwabaraKono(PAPER_STIFFNESS, 0.0)
    assert "effective_radius" not in _cache_fields(paper, 0.71, 0.54, PAPER_MASS, None)
    values = [calibrate_cached(probe, 0.8, 0.5, M_EFF, r) for r in (R_EFF, 2 * R_EFF)]
    assert values[0] != values[1] and len(list((tmp_path / "calibration").iterdir())) == 2
    calibrate_cached.cache_clear()
    assert [calibrate_cached(probe, 0.8, 0.5, M_EFF, r) for r in (R_EFF, 2 * R_EFF)] == values  # from disk


def test_calibration_of_a_k_form_law_ignores_the_radius_and_keeps_its_key(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANFLOW_CACHE_DIR", str(tmp_path))
    probe = KuwabaraKono(PAPER_STIFFNESS, 0.0)
    with_radius = calibrate_cached(probe, 0.71, 0.54, PAPER_MASS, 2.3e-3)
    assert calibrate_cached(probe, 0.71, 0.54, PAPER_MASS) == with_radius  # one entry: the same key
    assert len(list((tmp_path / "calibration").iterdir())) == 1
    stored = json.loads(next((tmp_path / "calibration").iterdir()).read_text())
    assert set(json.loads(stored["key"])) == {"law", "parameters", "restitution", "velocity", "effective_mass",
                                              "source"}


def test_material_laws_need_the_radius():
    with pytest.raises(ConfigError, match="^effective_radius: missing"):
        granflow.impact(HertzMaterial(E_STAR), 0.5, M_EFF)
    with pytest.raises(ConfigError, match="^effective_radius: missing"):
        granflow.calibrate("kuwabara_kono_material", 0.8, 0.5, M_EFF, effective_modulus=E_STAR)
    with pytest.raises(ConfigError, match="^effective_radius: must be > 0"):
        granflow.impact(HertzMaterial(E_STAR), 0.5, M_EFF, effective_radius=-1e-3)


def test_oblique_impact_takes_the_pair_radius():
    law = HertzMaterial(E_STAR)
    head_on = granflow.impact(law, 0.5, M_EFF, effective_radius=1e-3)
    oblique = granflow.impact(law, 0.5, M_EFF, tangential_velocity=0.1, radius=1e-3)  # on the base: R_eff = r
    assert (oblique.restitution, oblique.contact_time) == (head_on.restitution, head_on.contact_time)
    between = granflow.impact(law, 0.5, M_EFF, tangential_velocity=0.1, radius=2e-3, pair="grain_grain")
    assert between.contact_time == head_on.contact_time  # two grains of 2 mm: R_eff = 1 mm


@pytest.mark.parametrize("law", [HertzMaterial(E_STAR), KuwabaraKonoMaterial(E_STAR, 0.0),
                                 KuwabaraKonoMaterial(E_STAR, 5e-7)], ids=repr)
def test_material_laws_conform(law):
    check_contact_law(law, radius=R_EFF, mass=M_EFF)


def test_material_laws_are_registered():
    from granflow.registry import get_registry

    registry = get_registry()
    assert registry.get("contact_law", "hertz_material") is HertzMaterial
    assert registry.get("contact_law", "kuwabara_kono_material") is KuwabaraKonoMaterial
    assert KuwabaraKonoMaterial.parameter_names() == ("effective_modulus", "dissipation_time")
    assert KuwabaraKonoMaterial.damping_parameter == "dissipation_time"


def test_mixing_rule_values():
    assert effective_modulus(2.0e11, 0.3) == pytest.approx(2.0e11 / 0.91, rel=1e-15)  # rigid other body
    assert effective_modulus(2.0e11, 0.3, 2.0e11, 0.3) == pytest.approx(2.0e11 / 1.82, rel=1e-15)  # like bodies
    assert effective_modulus(*NYLON, *STEEL) == pytest.approx(E_STAR, rel=1e-15)
    assert effective_modulus(*NYLON, *STEEL) == effective_modulus(*STEEL, *NYLON)
    assert effective_modulus(1e9, 0.0) == pytest.approx(1e9, rel=1e-15)
    assert effective_modulus(1e9, -0.5) == pytest.approx(1e9 / 0.75, rel=1e-15)


@pytest.mark.parametrize("arguments, message", [
    ((0.0, 0.3), "young_modulus: must be > 0, got 0.0"),
    ((-2e11, 0.3), "young_modulus: must be > 0"),
    ((math.inf, 0.3), "young_modulus: must be finite"),
    ((2e11, 0.5), "poisson_ratio: must be "),
    ((2e11, -1.0), "poisson_ratio: must be "),
    ((2e11, "0.3"), "poisson_ratio: must be a number"),
    ((2e11, 0.3, 2e11), "other_poisson_ratio: missing"),
    ((2e11, 0.3, None, 0.3), "other_young_modulus: missing"),
    ((2e11, 0.3, 0.0, 0.3), "other_young_modulus: must be > 0"),
    ((2e11, 0.3, 2e11, 0.7), "other_poisson_ratio: must be "),
])
def test_mixing_rule_rejects_bad_values_naming_them(arguments, message):
    with pytest.raises(ConfigError) as caught:
        effective_modulus(*arguments)
    assert str(caught.value).startswith(message) and "\n" not in str(caught.value), str(caught.value)


def test_cli_effective_radius(capsys):
    command = ["impact", "--law", "hertz_material", "--velocity", "0.5", "--effective-mass", repr(M_EFF),
               "--param", f"effective_modulus={E_STAR!r}"]
    assert main([*command, "--effective-radius", repr(R_EFF)]) == 0
    printed = dict(line.split("=", 1) for line in capsys.readouterr().out.splitlines() if "=" in line)
    assert float(printed["contact_time "].split()[0]) == pytest.approx(hertz_time(K_EFF, 0.5), rel=5e-3)
    for extra, start in (([], "--effective-radius: missing"), (["--effective-radius", "-1"], "--effective-radius: must")):
        assert main([*command, *extra]) == 2
        err = capsys.readouterr().err
        assert len(err.splitlines()) == 1 and err.startswith(f"granflow: error: {start}"), err
