"""Diagnostics on constructed data: block averaging, collision typing of episode sequences."""
import math
import types

import numpy as np
import pytest

from granflow.contact import KuwabaraKono
from granflow.diagnostics import CollisionTyping
from granflow.diagnostics.blocking import block_average
from granflow.drive import Sine
from granflow.kernels.base_contacts import EPISODE_FIELDS, BaseContactLog

G = 9.81


def test_block_average_of_white_noise_is_the_naive_error():
    x = np.random.default_rng(0).normal(5.0, 2.0, 4096)
    estimate = block_average(x)
    assert estimate.converged and estimate.mean == pytest.approx(5.0, abs=0.1)
    assert estimate.stderr == pytest.approx(2.0 / math.sqrt(4096), rel=0.15)


def test_block_average_of_correlated_series_finds_the_true_error():
    rng = np.random.default_rng(1)
    phi, n = 0.9, 2**16
    x = np.empty(n)
    x[0] = 0.0
    for k in range(1, n):
        x[k] = phi * x[k - 1] + rng.normal()
    true_stderr = math.sqrt(1 / (1 - phi**2) * (1 + phi) / (1 - phi) / n)  # AR(1) variance of the mean
    estimate = block_average(x)
    assert estimate.converged and estimate.block_length > 8
    assert estimate.stderr == pytest.approx(true_stderr, rel=0.25)
    assert estimate.stderr > 3 * np.std(x) / math.sqrt(n)  # the naive error is far too small


def fake_simulation(gravity=G):
    base = types.SimpleNamespace(contact=types.SimpleNamespace(law=KuwabaraKono(1.47e7, 61.0)), effective_mass=6.74e-6,
                                 effective_radius=2.3e-3)  # the one species' grain–base model
    config = types.SimpleNamespace(run=types.SimpleNamespace(gravity=gravity),
                                   pair_models={"grain_base": types.SimpleNamespace(table=(base,))})
    return types.SimpleNamespace(config=config, driver=Sine(frequency=15.0, rms_velocity=0.54), dt=1e-7,
                                 step_count=10_000_000, measure_start=0.0, base_area=math.pi * 9e-3**2,
                                 base_log=BaseContactLog(2, 1e-7),
                                 state=types.SimpleNamespace(velocity=np.zeros((2, 3)), angular_velocity=np.zeros((2, 3)),
                                                             species=np.zeros(8, dtype=int)),
                                 stepper=types.SimpleNamespace(base_velocity=0.0))


def episode(grain, start, end, v_in, v_out, work=1e-7, u_in=0.0, u_out=0.0, **tangential):
    """One ended episode as ``drain`` gives it; ``tangential``: horizontal velocity and spin
    columns (e.g. ``grain_spin_x_in``), zero unless given."""
    values = dict(start=start, end=end, grain_velocity_in=v_in, base_velocity_in=u_in, grain_velocity_out=v_out,
                  base_velocity_out=u_out, work=work, max_overlap=1e-6)
    values.update({name: tangential.pop(name, 0.0) for name in EPISODE_FIELDS if name not in values})
    assert not tangential, tangential
    return {"grain": np.array([grain]), **{name: np.array([values[name]]) for name in EPISODE_FIELDS}}


def typed(*episodes, gravity=G):
    diagnostic = CollisionTyping()
    diagnostic.begin(fake_simulation(gravity))
    for e in episodes:
        diagnostic.record(types.SimpleNamespace(episodes=e))
    return diagnostic.interactions()


def test_one_episode_is_type_one():
    table = typed(episode(0, 0.0, 4e-5, -0.5, 0.4))
    assert list(table["interaction_type"]) == [1] and list(table["interaction_episodes"]) == [1]


def test_recatch_by_the_same_stroke_is_type_two():
    # the grain leaves at 0.05 m/s and is caught again 2 ms later, before its apex (5.1 ms)
    t_end = 4e-5
    gap = 2e-3
    table = typed(episode(0, 0.0, t_end, -0.5, 0.05), episode(0, t_end + gap, t_end + gap + 4e-5, 0.05 - G * gap, 0.3))
    assert list(table["interaction_type"]) == [2] and list(table["interaction_episodes"]) == [2]
    assert table["interaction_energy_gained"][0] == pytest.approx(2e-7)


def test_grain_riding_on_the_base_is_extended_type_two():
    pieces, t = [], 0.0
    for _ in range(5):  # five touches 0.2 ms apart, the grain never rising away
        pieces.append(episode(3, t, t + 1e-4, 0.2, 0.21))
        t += 1e-4 + 2e-4
        pieces[-1]["grain_velocity_out"][:] = 0.2 + G * 2e-4  # so the next touch continues the flight
    table = typed(*pieces)
    assert list(table["interaction_type"]) == [3] and list(table["interaction_episodes"]) == [5]


def test_one_sustained_contact_is_extended_type_two():
    table = typed(episode(0, 0.0, 1e-3, -0.3, 0.3))  # 1 ms against a Hertz contact time near 45 µs
    assert list(table["interaction_type"]) == [3]


def test_after_the_apex_a_new_interaction_starts():
    table = typed(episode(0, 0.0, 4e-5, -0.5, 0.1), episode(0, 0.03, 0.03004, 0.1 - G * 0.03, 0.2))
    assert list(table["interaction_type"]) == [1, 1]


def test_a_disturbed_flight_starts_a_new_interaction():
    gap = 2e-3  # before the apex, but arriving far faster than free fall allows: hit by a grain
    table = typed(episode(0, 0.0, 4e-5, -0.5, 0.05), episode(0, 4e-5 + gap, 8e-5 + gap, -0.4, 0.2))
    assert list(table["interaction_type"]) == [1, 1]


def test_type_fractions_and_flux_shares():
    diagnostic = CollisionTyping()
    diagnostic.begin(fake_simulation())
    for e in (episode(0, 0.0, 4e-5, -0.5, 0.4, work=3e-7), episode(1, 0.1, 0.101, -0.2, 0.2, work=1e-7)):
        diagnostic.record(types.SimpleNamespace(episodes=e))
    results = diagnostic.results()
    assert results["fraction_type_I"].value == 0.5 and results["fraction_type_extended_II"].value == 0.5
    assert results["heat_flux_share_type_I"].value == pytest.approx(0.75)
    assert results["heat_flux_by_phase"].value.sum() * 1.0 * fake_simulation().base_area == pytest.approx(4e-7)
    assert results["interaction_type"].attributes["flag_meanings"] == "type_I type_II extended_type_II"


def test_heat_flux_error_sees_through_the_anticorrelated_work():
    from granflow.diagnostics import HeatFlux

    rng = np.random.default_rng(3)
    n, sigma = 4000, 2.0
    dissipation = rng.normal(10.0, sigma, n)  # J per 1 s interval, independent
    energy = rng.uniform(0.0, 50.0, n + 1)  # a bounded bed energy, J
    work = dissipation + np.diff(energy)  # the energy balance, interval by interval
    diagnostic = HeatFlux()
    diagnostic.begin(types.SimpleNamespace(base_area=1.0, driver=types.SimpleNamespace(period=0.1)))
    for k in range(n):
        diagnostic.record(types.SimpleNamespace(start=k, end=k + 1.0, base_work=work[k], dissipated=dissipation[k],
                                                energy=energy[k + 1], episodes={"grain": np.zeros(0)}))
    estimate = diagnostic.estimate()
    naive = np.std(work, ddof=1) / math.sqrt(n)  # ~7 times too large here
    assert estimate.mean == pytest.approx(work.mean())
    assert estimate.stderr == pytest.approx(sigma / math.sqrt(n), rel=0.2)
    assert naive > 3 * estimate.stderr
    assert abs(estimate.mean - 10.0) < 3 * estimate.stderr


def test_summary_columns_are_scalar_results_and_timing_options_are_parameters():
    import attrs

    from granflow.analysis.sweep import Timing
    from granflow.diagnostics import HeatFlux, Profiles
    from granflow.registry import get_registry

    flux = HeatFlux()
    flux.begin(types.SimpleNamespace(base_area=1.0, driver=types.SimpleNamespace(period=0.1)))
    flux.record(types.SimpleNamespace(start=0.0, end=1.0, base_work=2.0, dissipated=1.0, energy=1.0,
                                      episodes={"grain": np.zeros(3)}))
    typing = CollisionTyping()
    typing.begin(fake_simulation())
    typing.record(types.SimpleNamespace(episodes=episode(0, 0.0, 4e-5, -0.5, 0.4)))
    assert Profiles.summary_columns() == () and len(CollisionTyping.summary_columns()) == 6
    for diagnostic in (flux, typing):
        results = diagnostic.results()
        for column in type(diagnostic).summary_columns():
            variable = results[column.name]
            assert (variable.units, variable.long_name, variable.dims) == (column.units, column.long_name, ())
            assert np.asarray(variable.value).dtype.kind == {"f8": "f", "i4": "i"}[column.kind], column.name
    assert [(o.rule, o.parameter, o.in_periods) for o in HeatFlux.timing_options()] == [("measure", "min_cycles", True)]
    for component in get_registry().components("diagnostic"):
        parameters = {field.alias for field in attrs.fields(component.cls) if field.init}
        for option in component.cls.timing_options():
            assert option.parameter in parameters and option.rule in attrs.fields_dict(Timing), (component.name, option)


def test_the_episode_log_records_tangential_velocity_and_spin_in_and_out():
    log = BaseContactLog(3, 1e-6)
    velocity = np.array([[0.1, -0.2, -0.5], [0.0, 0.0, 0.0], [0.3, 0.4, -0.1]])
    spin = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [-4.0, 5.0, -6.0]])
    overlap, force = np.array([1e-7, -1.0, 2e-7]), np.array([1.0, 0.0, 2.0])
    log.record(0.0, overlap, velocity, 0.05, force, spin)  # grains 0 and 2 touch: their values in
    assert log.open[[0, 2], 5:].tolist() == [[0.1, -0.2, 1.0, 2.0, 3.0], [0.3, 0.4, -4.0, 5.0, -6.0]]
    later_velocity, later_spin = velocity + 0.01, spin * 2.0
    log.record(1e-6, overlap, later_velocity, 0.05, force, later_spin)  # still touching: the ins stay
    assert log.open[0, 5:].tolist() == [0.1, -0.2, 1.0, 2.0, 3.0]
    log.record(2e-6, np.array([-1.0, -1.0, 3e-7]), later_velocity, 0.06, force, later_spin)  # grain 0 leaves
    still = log.open_episodes(3e-6, later_velocity, 0.07, later_spin)
    ended = log.drain()
    assert ended["grain"].tolist() == [0] and still["grain"].tolist() == [2]
    expected_in = dict(grain_velocity_x_in=0.1, grain_velocity_y_in=-0.2, grain_spin_x_in=1.0, grain_spin_y_in=2.0,
                       grain_spin_z_in=3.0)
    for name, value in {**expected_in, "grain_velocity_x_out": later_velocity[0, 0],
                        "grain_velocity_y_out": later_velocity[0, 1], "grain_spin_x_out": 2.0, "grain_spin_y_out": 4.0,
                        "grain_spin_z_out": 6.0}.items():
        assert ended[name][0] == value, name
    assert (ended["start"][0], ended["end"][0], ended["grain_velocity_in"][0], ended["grain_velocity_out"][0],
            ended["base_velocity_in"][0], ended["base_velocity_out"][0]) == (0.0, 2e-6, -0.5, later_velocity[0, 2], 0.05, 0.06)
    assert ended["work"][0] == pytest.approx(2 * 1.0 * 0.05 * 1e-6) and ended["max_overlap"][0] == 1e-7
    assert (still["grain_spin_z_in"][0], still["grain_spin_z_out"][0], still["grain_velocity_y_out"][0]) \
        == (-6.0, -12.0, later_velocity[2, 1])


def test_the_episode_log_without_rotation_has_zero_spin_and_the_frictionless_columns():
    velocity = np.array([[0.1, -0.2, -0.5], [0.3, 0.4, -0.1]])
    logs = []
    for spin in (None, np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])):
        log = BaseContactLog(2, 1e-6)
        log.record(0.0, np.array([1e-7, 2e-7]), velocity, 0.05, np.array([1.0, 2.0]), spin)
        log.record(1e-6, np.array([-1.0, -1.0]), velocity * 0.5, 0.06, np.zeros(2), spin)
        logs.append(log.drain())
    frictionless, rotating = logs
    for name in EPISODE_FIELDS:
        if "spin" in name:
            assert not frictionless[name].any(), name
        else:
            assert np.array_equal(frictionless[name], rotating[name]), name
    assert frictionless["grain_velocity_x_out"].tolist() == [0.05, 0.15]
    assert list(EPISODE_FIELDS[:8]) == ["start", "end", "grain_velocity_in", "base_velocity_in",
                                        "grain_velocity_out", "base_velocity_out", "work", "max_overlap"]


def test_an_old_checkpoint_of_the_log_restores_with_zero_spin():
    log = BaseContactLog(2, 1e-6)
    log.restore({"touching": np.array([1, 0], dtype=np.int8), "open": np.ones((2, 5)),
                 "drained": [(np.array([1]), np.ones((1, 8)))]})
    assert log.open[0].tolist() == [1.0] * 5 + [0.0] * 5
    ended = log.drain()
    assert ended["work"].tolist() == [1.0] and ended["grain_spin_x_out"].tolist() == [0.0]


def test_collision_typing_reports_tangential_velocity_and_spin_per_interaction_and_type():
    t_end, gap = 4e-5, 2e-3
    twice = (episode(0, 0.0, t_end, -0.5, 0.05, grain_velocity_x_in=0.3, grain_velocity_y_in=0.4, grain_spin_x_in=2.0,
                     grain_velocity_x_out=9.0, grain_spin_z_out=9.0),  # the outs of the first episode are not kept
             episode(0, t_end + gap, t_end + gap + 4e-5, 0.05 - G * gap, 0.3, grain_velocity_x_in=9.0,
                     grain_velocity_x_out=0.06, grain_velocity_y_out=-0.08, grain_spin_x_out=1.0, grain_spin_y_out=2.0,
                     grain_spin_z_out=-2.0))
    once = episode(1, 0.1, 0.10004, -0.5, 0.4, grain_velocity_x_in=-1.0, grain_spin_z_in=-5.0,
                   grain_velocity_y_out=0.5, grain_spin_y_out=3.0)
    diagnostic = CollisionTyping()
    diagnostic.begin(fake_simulation())
    for e in (*twice, once):
        diagnostic.record(types.SimpleNamespace(episodes=e))
    results = diagnostic.results()
    assert results["interaction_type"].value.tolist() == [2, 1]
    expected = {"interaction_incoming_tangential_velocity_x": [0.3, -1.0],
                "interaction_incoming_tangential_velocity_y": [0.4, 0.0],
                "interaction_outgoing_tangential_velocity_x": [0.06, 0.0],
                "interaction_outgoing_tangential_velocity_y": [-0.08, 0.5],
                "interaction_incoming_spin_x": [2.0, 0.0], "interaction_incoming_spin_z": [0.0, -5.0],
                "interaction_outgoing_spin_y": [2.0, 3.0], "interaction_outgoing_spin_z": [-2.0, 0.0],
                "interaction_incoming_tangential_speed": [0.5, 1.0], "interaction_outgoing_tangential_speed": [0.1, 0.5],
                "interaction_incoming_spin": [2.0, 5.0], "interaction_outgoing_spin": [3.0, 3.0]}
    for name, values in expected.items():
        variable = results[name]
        assert variable.value == pytest.approx(values), name
        assert variable.dims == ("interaction",) and variable.events, name
        assert variable.units == ("rad s-1" if "spin" in name else "m s-1"), name
    assert results["mean_incoming_tangential_speed_type_II"].value == pytest.approx(0.5)
    assert results["mean_outgoing_spin_type_I"].value == pytest.approx(3.0)
    assert results["mean_incoming_spin_type_I"].units == "rad s-1"
    assert math.isnan(results["mean_incoming_spin_type_extended_II"].value)
