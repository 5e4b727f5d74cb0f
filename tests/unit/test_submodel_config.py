"""Tangential and rolling sub-models in a config: parsing, one-line errors, to_dict (and the run
identity of frictionless configs, unchanged), grains.inertia_factor, dt: auto, the registry."""
import hashlib
import json
import math
import types
import warnings

import attrs
import pytest
import yaml

from granflow.cli import main
from granflow.config import load_config
from granflow.io.layout import identity_data
from granflow.contact import (ContactFriction, LinearHistory, LinearNoHistory, Mindlin, SpringDashpotSlider,
                              TangentialModel, hertz_contact_time)
from granflow.errors import ConfigError, PluginError
from granflow.registry import build_registry, get_registry
from granflow.timestep import AUTO_FRACTION, resolve_time_step, shortest_contact_time
from tests.conftest import CONFIGS, PAPER_MASS, PAPER_STIFFNESS

PAPER = str(CONFIGS / "sheikh2015.yaml")
TANGENTIAL = "{type: linear_history, stiffness: 1.0e4, damping: 1.0e-3, friction: 0.5}"
ROLLING = "{type: sds, stiffness: 1.0e3, damping: 0.0, friction: 0.1}"
PAPER_DIGEST = "0d5886d0bc3a8064"
"""sha256 of the paper config's to_dict() before sub-models (and run.threads) existed: what the run
identity hashes of it (``identity_data``) is still that."""


def digest(config):
    return hashlib.sha256(json.dumps(identity_data(config), default=repr).encode()).hexdigest()[:16]


def test_frictionless_configs_are_unchanged():
    config = load_config(PAPER)
    assert all(contact.friction == ContactFriction() and not contact.friction.active
               for contact in config.contacts.values())
    assert not config.rotating and config.grains.species[0].inertia_factor == 0.4
    data = config.to_dict()
    assert "inertia_factor" not in data["grains"]
    assert not any({"tangential", "rolling"} & set(contact) for contact in data["contacts"].values())
    assert digest(config) == PAPER_DIGEST  # run ids of frictionless runs stay what they were
    assert resolve_time_step(config) == shortest_contact_time(config)[0] / AUTO_FRACTION


def test_sub_models_parse_and_round_trip(tmp_path):
    config = load_config(PAPER, [f"contacts.grain_base.tangential={TANGENTIAL}",
                                 f"contacts.grain_grain.rolling={ROLLING}"])
    base, grains = config.contacts["grain_base"], config.contacts["grain_grain"]
    assert base.friction == ContactFriction(tangential=LinearHistory(1e4, 1e-3, 0.5))
    assert grains.friction == ContactFriction(rolling=SpringDashpotSlider(1e3, 0.0, 0.1))
    assert base.calibrated and base.restitution == 0.71  # the normal law is calibrated as before
    assert config.rotating and not config.contacts["grain_wall"].friction.active
    data = config.to_dict()
    assert data["contacts"]["grain_base"]["tangential"] == {"type": "linear_history", "stiffness": 1e4,
                                                            "damping": 1e-3, "friction": 0.5}
    assert data["contacts"]["grain_grain"]["rolling"] == {"type": "sds", "stiffness": 1e3, "damping": 0.0,
                                                          "friction": 0.1}
    assert "tangential" not in data["contacts"]["grain_wall"] and data["grains"]["inertia_factor"] == 0.4
    path = tmp_path / "resolved.yaml"
    path.write_text(yaml.safe_dump(data))
    assert load_config(path) == config


def test_null_sub_model_is_absent_and_inertia_factor_is_kept_when_set():
    assert load_config(PAPER, ["contacts.grain_base.tangential=null"]) == load_config(PAPER)
    config = load_config(PAPER, ["grains.inertia_factor=0.5"])
    assert config.grains.species[0].inertia_factor == 0.5
    assert config.to_dict()["grains"]["inertia_factor"] == 0.5  # not the default: recorded (and reloadable)


def cli_error(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "Traceback" not in captured.err, captured
    return lines[0]


@pytest.mark.parametrize("override, expected", [
    ("contacts.grain_base.tangential={type: sliding}",
     "contacts.grain_base.tangential.type: unknown tangential model 'sliding' (known: linear_history, "
     "linear_nohistory, mindlin, mindlin_rescale"),
    ("contacts.grain_base.tangential={stiffness: 1.0e4}", "contacts.grain_base.tangential.type: missing (required)"),
    ("contacts.grain_base.tangential={type: linear_history, stiffness: 1.0e4, damping: 0}",
     "contacts.grain_base.tangential.friction: missing (required)"),
    ("contacts.grain_base.tangential={type: linear_history, stiffness: 1.0e4, damping: 0, friction: -0.5}",
     "contacts.grain_base.tangential.friction: must be >= 0, got -0.5"),
    ("contacts.grain_wall.tangential={type: linear_history, stiffness: 1.0e4, damping: 0, friction: 0.5, mu: 1}",
     "contacts.grain_wall.tangential.mu: unknown key (known: stiffness, damping, friction)"),
    ("contacts.grain_grain.tangential={type: mindlin, shear_modulus: -1, damping: 0, friction: 0.5}",
     "contacts.grain_grain.tangential.shear_modulus: must be > 0"),
    ("contacts.grain_base.tangential=0.5", "contacts.grain_base.tangential: must be a mapping with a 'type' key"),
    ("contacts.grain_base.rolling={type: linear_history, stiffness: 1.0e4, damping: 0, friction: 0.5}",
     "contacts.grain_base.rolling.type: unknown rolling model 'linear_history' (known: sds"),
    ("contacts.grain_base.rolling={type: sds, stiffness: 1.0e3, damping: fast, friction: 0.1}",
     "contacts.grain_base.rolling.damping: must be a number"),
    ("grains.inertia_factor=0", "grains.inertia_factor: must be in (0, 1], got 0.0"),
    ("grains.inertia_factor=1.2", "grains.inertia_factor: must be in (0, 1], got 1.2"),
])
def test_bad_sub_model_names_key(capsys, override, expected):
    assert expected in cli_error(capsys, "validate", PAPER, "--set", override)


def test_sub_model_time_scales_set_dt_auto():
    """dt: auto is 1/100 of the shortest of the contact times and the sub-models' time scales."""
    f, m, r = 0.4, PAPER_MASS, 2.3e-3
    contact_dt = resolve_time_step(load_config(PAPER))
    soft = load_config(PAPER, [f"contacts.grain_base.tangential={TANGENTIAL}"])
    assert resolve_time_step(soft) == contact_dt  # a soft spring: the contact time still rules
    k = 1.0e7  # a stiff rolling spring between grains: π / √(k / (2 f m)), R_eff = r/2
    stiff = load_config(PAPER, [f"contacts.grain_grain.rolling={{type: sds, stiffness: {k}, damping: 0, friction: 0.1}}"])
    assert resolve_time_step(stiff) == pytest.approx(math.pi / math.sqrt(k / (2 * f * m)) / AUTO_FRACTION, rel=1e-12)
    wall = load_config(PAPER, [f"contacts.grain_wall.rolling={{type: sds, stiffness: {k}, damping: 0, friction: 0.1}}"])
    assert resolve_time_step(wall) == pytest.approx(math.pi / math.sqrt(k / (f * m)) / AUTO_FRACTION, rel=1e-12)
    slip = load_config(PAPER, [f"contacts.grain_base.tangential={{type: linear_history, stiffness: {k}, damping: 0, "
                               "friction: 0.5}", "grains.inertia_factor=0.5"])
    assert resolve_time_step(slip) == pytest.approx(math.pi / math.sqrt(k * (1 + 1 / 0.5) / m) / AUTO_FRACTION)
    gamma = 0.1  # a dashpot relaxes in m_eff / ((1 + 1/f) γ) between grains (m_eff = m/2)
    viscous = load_config(PAPER, [f"contacts.grain_grain.tangential={{type: linear_nohistory, damping: {gamma}, "
                                  "friction: 0.5}"])
    assert resolve_time_step(viscous) == pytest.approx(m / 2 / ((1 + 1 / f) * gamma) / AUTO_FRACTION)
    mindlin = load_config(PAPER, ["contacts.grain_base.tangential={type: mindlin, shear_modulus: 3.0e10, damping: 0, "
                                  "friction: 0.3}"])
    contact = mindlin.contacts["grain_base"]
    expected = contact.friction.tangential.time_scale(contact.law, m, r, 0.54, (1 + 1 / f) / m)
    assert resolve_time_step(mindlin) == expected / AUTO_FRACTION < contact_dt
    assert hertz_contact_time(PAPER_STIFFNESS, m / 2, 0.54) / AUTO_FRACTION == pytest.approx(contact_dt, rel=1e-9)


def test_too_large_dt_warning_names_pair_type_and_sub_model():
    override = "contacts.grain_grain.rolling={type: sds, stiffness: 1.0e7, damping: 0, friction: 0.1}"
    with pytest.warns(UserWarning, match=r"run.dt = 1e-06 s exceeds 1/20 of the grain_grain rolling model 'sds' "
                                         r"time scale"):
        resolve_time_step(load_config(PAPER, [override, "run.dt=1e-6"]))
    with pytest.warns(UserWarning, match="of the grain_grain contact time"):
        resolve_time_step(load_config(PAPER, ["run.dt=3e-6"]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        resolve_time_step(load_config(PAPER, [f"contacts.grain_base.tangential={TANGENTIAL}", "run.dt=3e-7"]))


@attrs.frozen
class Sticky(LinearNoHistory):
    """A plugin's tangential model (a renamed built-in)."""

    name = "sticky"


def test_sub_models_register_through_their_hooks(capsys):
    from granflow.hookspecs import hookimpl

    registry = build_registry(extra_plugins=[types.SimpleNamespace(granflow_tangential_models=hookimpl(lambda: [Sticky]))])
    config = load_config(PAPER, ["contacts.grain_wall.tangential={type: sticky, damping: 0.1, friction: 0.2}"],
                         registry=registry)
    assert config.contacts["grain_wall"].friction.tangential == Sticky(0.1, 0.2)
    with pytest.raises(ConfigError, match="^contacts.grain_wall.tangential.type: unknown tangential model 'sticky'"):
        load_config(PAPER, ["contacts.grain_wall.tangential={type: sticky, damping: 0.1, friction: 0.2}"])
    with pytest.raises(PluginError, match="not a subclass of granflow.contact.submodel.RollingModel"):
        build_registry(extra_plugins=[types.SimpleNamespace(granflow_rolling_models=hookimpl(lambda: [Sticky]))])
    assert issubclass(get_registry().get("tangential_model", "mindlin"), TangentialModel)
    assert get_registry().get("tangential_model", "mindlin") is Mindlin
    assert main(["plugins"]) == 0
    listed = capsys.readouterr().out
    assert "tangential models:" in listed and "rolling models:" in listed
    assert "granflow.contact.rolling.SpringDashpotSlider" in listed and "mindlin_rescale" in listed


def test_an_impacts_largest_overlap_is_read_back_from_the_disk_cache(tmp_path, monkeypatch):
    """A later run takes the sub-models' time scales from the cache, without a root search."""
    import scipy.optimize

    from granflow.contact import submodel
    from granflow.contact.kuwabara_kono import KuwabaraKono

    monkeypatch.setenv("GRANFLOW_CACHE_DIR", str(tmp_path))
    law = KuwabaraKono(1.47e7, 0.0)
    computed = submodel.impact_overlap(law, 6.74e-6, 0.54)
    assert 0.5 * 6.74e-6 * 0.54**2 == pytest.approx(0.4 * 1.47e7 * computed**2.5, rel=1e-12)

    def no_search(*args, **kwargs):
        raise AssertionError("searched again")

    monkeypatch.setattr(scipy.optimize, "brentq", no_search)
    assert submodel.impact_overlap(law, 6.74e-6, 0.54) == computed  # exactly, from disk
    with pytest.raises(AssertionError, match="searched again"):  # another impact: another key
        submodel.impact_overlap(law, 6.74e-6, 0.3)
