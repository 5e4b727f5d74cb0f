"""The heat-flux estimators (flux_estimators) on constructed interval records whose values are
known: a grain's kinetic-energy gain, the work against gravity of a grain carried through a
known lift, the net flux as base work minus grain–base losses, the lid, spin, the grouping of
episodes into interactions, the interval an interaction counts in, replicas, checkpoints."""
import math
import pickle
import types

import numpy as np
import pytest

from granflow.config.schema import PAIR_TYPES
from granflow.diagnostics import FluxEstimators
from granflow.diagnostics.flux_estimators import ATTRIBUTES, COLLISION_ESTIMATORS, DIFFERENCE, ESTIMATORS
from granflow.drive import Sine
from granflow.kernels.base_contacts import EPISODE_FIELDS, BaseContactLog
from granflow.kernels.numpy_friction import MECHANISMS

G = 9.81
MASS = 6.74e-6
AREA = math.pi * 9e-3**2
DRIVER = Sine(frequency=15.0, rms_velocity=0.54)


def fake_simulation(grains=2, inertia=None, gravity=G, moving_lid=False):
    """What the diagnostic reads of a Simulation: gravity, driver, base area, masses (and
    inertia), the episode log and the state at the end (nothing touching)."""
    state = types.SimpleNamespace(mass=np.full(grains, MASS), inertia=inertia, velocity=np.zeros((grains, 3)),
                                  angular_velocity=np.zeros((grains, 3)), species=np.zeros(grains, dtype=int))
    return types.SimpleNamespace(config=types.SimpleNamespace(run=types.SimpleNamespace(gravity=gravity)),
                                 driver=DRIVER, dt=1e-7, step_count=0, base_area=AREA, moving_lid=moving_lid,
                                 base_log=BaseContactLog(grains, 1e-7), state=state,
                                 stepper=types.SimpleNamespace(base_velocity=0.0))


def episode(grain, start, end, v_in, v_out, work=0.0, spin_in=(0.0, 0.0, 0.0), spin_out=(0.0, 0.0, 0.0)):
    """One ended episode as the log's ``drain`` gives it: velocities (x, y, z) in and out."""
    values = dict(start=start, end=end, grain_velocity_in=v_in[2], grain_velocity_out=v_out[2], base_velocity_in=0.0,
                  base_velocity_out=0.0, work=work, max_overlap=1e-6, grain_velocity_x_in=v_in[0],
                  grain_velocity_y_in=v_in[1], grain_velocity_x_out=v_out[0], grain_velocity_y_out=v_out[1])
    values.update({f"grain_spin_{axis}_{when}": spin[k] for when, spin in (("in", spin_in), ("out", spin_out))
                   for k, axis in enumerate("xyz")})
    assert set(values) == set(EPISODE_FIELDS)
    return values


def record(start, end, episodes=(), work=0.0, dissipated=0.0, energy=0.0, lid_work=0.0, losses=None):
    """An IntervalRecord-like record of one output interval holding ``episodes``."""
    table = {"grain": np.array([e[0] for e in episodes], dtype=int),
             **{name: np.array([e[1][name] for e in episodes], dtype=float) for name in EPISODE_FIELDS}}
    return types.SimpleNamespace(start=start, end=end, base_work=work, dissipated=dissipated, energy=energy,
                                 lid_work=lid_work, losses=np.zeros((len(PAIR_TYPES), len(MECHANISMS)))
                                 if losses is None else losses, episodes=table, steps=1)


def measured(records, **simulation):
    diagnostic = FluxEstimators()
    diagnostic.begin(fake_simulation(**simulation))
    for r in records:
        diagnostic.record(r)
    return diagnostic, diagnostic.results()


def kinetic(v):
    return 0.5 * MASS * float(np.dot(v, v))


def test_one_episode_gives_its_kinetic_energy_gain_per_area_and_time():
    v_in, v_out = (0.1, -0.2, -0.5), (0.1, -0.2, 0.4)
    _, results = measured([record(0.0, 0.5, [(0, episode(0, 0.1, 0.10004, v_in, v_out))]),
                           record(0.5, 1.0)])
    expected = (kinetic(v_out) - kinetic(v_in)) / (1.0 * AREA)
    for name in ("collision_heat_flux", "collision_heat_flux_first_episode", "collision_heat_flux_with_spin"):
        assert results[name].value == pytest.approx(expected, rel=1e-12), name
    assert expected < 0 and results["collision_spin_flux"].value == 0.0  # it left slower than it came
    assert results["collision_heat_flux_per_interval"].value.tolist() == pytest.approx([2 * expected, 0.0])
    assert results["flux_interactions"].value == 1


def test_an_interaction_counts_first_contact_to_last_separation_and_its_first_episode_alone():
    # type II: the grain leaves at 0.05 m/s and the same stroke catches it 2 ms later, before its apex
    gap, t_c = 2e-3, 4e-5
    first = episode(0, 0.0, t_c, (0.3, 0.0, -0.5), (0.3, 0.0, 0.05))
    second = episode(0, t_c + gap, 2 * t_c + gap, (0.3, 0.0, 0.05 - G * gap), (0.2, 0.1, 0.9))
    _, results = measured([record(0.0, 1.0, [(0, first), (0, second)])])
    assert results["flux_interactions"].value == 1
    whole = kinetic((0.2, 0.1, 0.9)) - kinetic((0.3, 0.0, -0.5))
    assert results["collision_heat_flux"].value == pytest.approx(whole / AREA, rel=1e-12)
    once = kinetic((0.3, 0.0, 0.05)) - kinetic((0.3, 0.0, -0.5))
    assert results["collision_heat_flux_first_episode"].value == pytest.approx(once / AREA, rel=1e-12)


def test_a_grain_carried_through_a_known_lift_gives_the_work_against_gravity():
    # one long episode from the bottom of the stroke (z_b = 0) half a period on, to its top (z_b = 2a)
    period, a = DRIVER.period, DRIVER.a
    bottom = (math.pi / 2 - DRIVER.phase_offset) / DRIVER.omega % period  # sin(ωt + φ) = 1: z_b = 0
    start, end = bottom, bottom + period / 2
    assert DRIVER.motion(start)[0] == pytest.approx(0.0, abs=1e-12) and DRIVER.motion(end)[0] == pytest.approx(2 * a)
    v = (0.0, 0.0, 0.0)  # at rest on the base at both turning points
    _, results = measured([record(0.0, 1.0, [(0, episode(0, start, end, v, v))])])
    lift = MASS * G * 2 * a / AREA
    assert results["collision_lift_flux"].value == pytest.approx(lift, rel=1e-9)
    assert results["collision_heat_flux"].value == 0.0
    assert results["collision_heat_flux_without_gravity"].value == pytest.approx(lift, rel=1e-9)
    _, weightless = measured([record(0.0, 1.0, [(0, episode(0, start, end, v, v))])], gravity=0.0)
    assert weightless["collision_lift_flux"].value == 0.0


def test_the_net_flux_is_the_base_work_minus_the_grain_base_losses_of_every_mechanism():
    losses = np.zeros((len(PAIR_TYPES), len(MECHANISMS)))
    losses[PAIR_TYPES.index("grain_base")] = [1e-6, 2e-7, 5e-8]  # normal, tangential, rolling
    losses[PAIR_TYPES.index("grain_grain")] = [4e-6, 0.0, 0.0]  # not the base's: not subtracted
    losses[PAIR_TYPES.index("grain_lid")] = [3e-7, 0.0, 0.0]
    records = [record(0.0, 0.25, work=5e-6, dissipated=losses.sum(), losses=losses, lid_work=7e-7),
               record(0.25, 0.5, work=3e-6, dissipated=losses.sum(), losses=losses, lid_work=7e-7)]
    _, fixed = measured(records)
    net = (8e-6 - 2 * 1.25e-6) / (0.5 * AREA)
    assert fixed["net_heat_flux"].value == pytest.approx(net, rel=1e-12)
    assert fixed["net_heat_flux_per_interval"].value.tolist() == pytest.approx(
        [(5e-6 - 1.25e-6) / (0.25 * AREA), (3e-6 - 1.25e-6) / (0.25 * AREA)])
    assert fixed["boundary_net_heat_flux"].value == pytest.approx(net + 2 * 7e-7 / (0.5 * AREA), rel=1e-12)
    assert fixed["dissipation_rate_grain_base_tangential"].value == pytest.approx(2e-7 / (0.25 * AREA), rel=1e-12)
    assert fixed["dissipation_rate_grain_grain_normal"].value == pytest.approx(4e-6 / (0.25 * AREA), rel=1e-12)
    assert fixed["dissipation_rate_grain_wall_rolling"].value == 0.0
    from granflow.diagnostics import HeatFlux

    heat_flux = HeatFlux()
    heat_flux.begin(fake_simulation())
    for r in records:
        heat_flux.record(r)
    gross = heat_flux.results()
    assert fixed["gross_heat_flux"].value == pytest.approx(gross["mean_heat_flux"].value, rel=1e-12)
    assert fixed["gross_heat_flux_stderr"].value == pytest.approx(gross["mean_heat_flux_stderr"].value, rel=1e-12)
    _, moving = measured(records, moving_lid=True)  # a moving lid's losses are the boundary's too
    assert moving["net_heat_flux"].value == pytest.approx(net, rel=1e-12)
    assert moving["boundary_heat_flux"].value == pytest.approx((8e-6 + 1.4e-6) / (0.5 * AREA), rel=1e-12)
    assert moving["boundary_net_heat_flux"].value == pytest.approx(net + 2 * (7e-7 - 3e-7) / (0.5 * AREA), rel=1e-12)


def test_without_a_dissipation_split_the_net_flux_is_unknown():
    missing = record(0.0, 1.0, work=1e-6)
    missing.losses = None
    _, results = measured([missing])
    assert math.isnan(results["net_heat_flux"].value) and results["boundary_heat_flux"].value > 0


def test_spin_counts_the_rotational_energy_with_the_grain_inertia():
    inertia = np.array([2e-12, 3e-12])
    e = episode(1, 0.0, 1e-4, (0.0, 0.0, -0.5), (0.0, 0.0, 0.5), spin_in=(10.0, 0.0, 0.0), spin_out=(0.0, 30.0, 40.0))
    _, results = measured([record(0.0, 1.0, [(1, e)])], inertia=inertia)
    spin = 0.5 * 3e-12 * (50.0**2 - 10.0**2) / AREA
    assert results["collision_spin_flux"].value == pytest.approx(spin, rel=1e-12)
    assert results["collision_heat_flux_with_spin"].value == pytest.approx(spin, rel=1e-12)  # |v| unchanged
    assert results["collision_heat_flux"].value == pytest.approx(0.0, abs=1e-18)


def test_an_interaction_counts_in_the_interval_its_last_episode_ended_in():
    gap, t_c = 2e-3, 4e-5
    first = episode(0, 0.999 - t_c, 0.999, (0.0, 0.0, -0.5), (0.0, 0.0, 0.05))  # ends in interval 0
    second = episode(0, 0.999 + gap, 0.999 + gap + t_c, (0.0, 0.0, 0.05 - G * gap), (0.0, 0.0, 0.9))  # in 1
    diagnostic, results = measured([record(0.0, 1.0, [(0, first)]), record(1.0, 2.0, [(0, second)])])
    per_interval = results["collision_heat_flux_per_interval"].value
    assert per_interval[0] == 0.0 and per_interval[1] == pytest.approx((kinetic((0, 0, 0.9)) - kinetic((0, 0, -0.5)))
                                                                       / AREA, rel=1e-12)
    difference = diagnostic.series()[DIFFERENCE]
    assert difference == pytest.approx(per_interval - results["net_heat_flux_per_interval"].value)
    assert results["flux_estimators_converged"].attributes["flux_estimator"].split() == [*ESTIMATORS, DIFFERENCE]


def test_a_grain_still_on_the_base_at_the_end_counts_with_its_velocity_then():
    simulation = fake_simulation()
    diagnostic = FluxEstimators()
    diagnostic.begin(simulation)
    diagnostic.record(record(0.0, 1.0))
    log = simulation.base_log  # grain 1 touches at t = 0.9 and still does at the end
    log.record(0.9, np.array([-1.0, 1e-7]), np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -0.4]]), 0.0, np.zeros(2))
    simulation.step_count, simulation.dt = 10, 0.1
    simulation.state.velocity[1] = (0.0, 0.0, 0.1)
    results = diagnostic.results()
    assert results["flux_interactions"].value == 1
    assert results["collision_heat_flux"].value == pytest.approx((kinetic((0, 0, 0.1)) - kinetic((0, 0, -0.4))) / AREA)


def test_every_estimator_states_its_frame_its_energy_and_whether_a_lid_counts():
    _, results = measured([record(0.0, 1.0, work=1e-6)])
    for name in (*ESTIMATORS, DIFFERENCE):
        variable = results[name]
        assert variable.units == "W m-2" and "lab frame" in variable.long_name, name
        assert variable.attributes == ATTRIBUTES[name] and variable.attributes["frame"] == "lab", name
        assert variable.attributes["lid_work_counted"] == (1 if name.startswith("boundary") else 0), name
        assert ("lid" in variable.long_name) or name == DIFFERENCE, name
    assert ATTRIBUTES["collision_heat_flux_with_spin"]["energy"] == "translational and rotational kinetic"
    for column in FluxEstimators.summary_columns():
        if column.name.endswith("_replica_stderr"):
            continue  # a combined result of replicas only
        variable = results[column.name]
        assert (variable.units, variable.dims) == (column.units, ()), column.name
        assert np.asarray(variable.value).dtype.kind == {"f8": "f", "i4": "i"}[column.kind], column.name


def test_collision_estimators_carry_the_net_flux_error_plus_that_of_their_difference():
    rng = np.random.default_rng(4)
    records, energy = [], rng.uniform(0.0, 1e-5, 513)
    for k in range(512):
        gain = 1e-6 * rng.uniform(0.5, 1.5)
        e = episode(k % 2, k + 0.5, k + 0.5001, (0.0, 0.0, -0.5), (0.0, 0.0, math.sqrt(0.25 + 2 * gain / MASS)))
        work = gain + energy[k + 1] - energy[k] + 1e-8 * rng.normal()  # the balance, with a bounded term
        records.append(record(float(k), k + 1.0, [(k % 2, e)], work=work, dissipated=gain, energy=energy[k + 1]))
    diagnostic, results = measured(records)
    estimates = diagnostic.estimates()
    net, difference = estimates["net_heat_flux"], diagnostic.estimates()[DIFFERENCE]
    assert results["collision_heat_flux_stderr"].value == pytest.approx(net.stderr + difference.stderr)
    assert results["collision_heat_flux"].value == pytest.approx(results["net_heat_flux"].value, rel=0.02)
    assert set(COLLISION_ESTIMATORS) <= set(estimates)


def test_replicas_combine_with_the_scatter_between_them():
    runs = []
    for scale in (1.0, 1.2, 0.9):
        e = episode(0, 0.1, 0.10004, (0.0, 0.0, -0.5), (0.0, 0.0, 0.5 * scale))
        runs.append(measured([record(0.0, 0.5, [(0, e)], work=1e-6), record(0.5, 1.0, work=1e-6)])[1])
    combined = FluxEstimators.combine(runs)
    values = np.array([run["collision_heat_flux"].value for run in runs])
    assert combined["collision_heat_flux"].value == pytest.approx(values.mean())
    assert combined["collision_heat_flux_replica_stderr"].value == pytest.approx(values.std(ddof=1) / math.sqrt(3))
    errors = np.array([run["collision_heat_flux_stderr"].value for run in runs])
    assert combined["collision_heat_flux_stderr"].value == pytest.approx(np.sqrt(np.sum(errors**2)) / 3)
    assert combined["collision_heat_flux_per_interval_per_replica"].value.shape == (3, 2)


def test_each_replica_takes_only_its_own_grains_still_on_the_base():
    simulation = fake_simulation(grains=4)
    first, second = FluxEstimators(), FluxEstimators()
    simulation.replica_list = [types.SimpleNamespace(grains=slice(0, 2)), types.SimpleNamespace(grains=slice(2, 4))]
    simulation.diagnostics = [[first], [second]]
    for diagnostic in (first, second):
        diagnostic.begin(simulation)
        diagnostic.record(record(0.0, 1.0))
    velocity = np.zeros((4, 3))
    velocity[3, 2] = -0.4
    simulation.base_log.record(0.5, np.array([-1.0, -1.0, -1.0, 1e-7]), velocity, 0.0, np.zeros(4))
    simulation.step_count, simulation.dt = 10, 0.1
    assert first.results()["flux_interactions"].value == 0
    assert second.results()["flux_interactions"].value == 1


def test_a_checkpointed_state_restores_to_the_same_results():
    gap, t_c = 2e-3, 4e-5
    first = episode(0, 0.5, 0.5 + t_c, (0.0, 0.0, -0.5), (0.0, 0.0, 0.05))
    second = episode(0, 0.5 + gap, 0.5 + gap + t_c, (0.0, 0.0, 0.05 - G * gap), (0.0, 0.0, 0.9))
    whole, expected = measured([record(0.0, 1.0, [(0, first)]), record(1.0, 2.0, [(0, second)])])
    halfway = FluxEstimators()
    assert pickle.loads(pickle.dumps(halfway.checkpoint()))["_typing"] is None  # while settling: nothing begun
    halfway.begin(fake_simulation())
    halfway.record(record(0.0, 1.0, [(0, first)]))
    saved = pickle.loads(pickle.dumps(halfway.checkpoint()))  # as the run's checkpoint file holds it
    resumed = FluxEstimators()
    resumed.begin(fake_simulation())
    resumed.restore(saved)
    resumed.record(record(1.0, 2.0, [(0, second)]))
    results = resumed.results()
    for name in ("collision_heat_flux", "collision_heat_flux_first_episode", "flux_interactions"):
        assert results[name].value == expected[name].value, name


def test_closed_interactions_are_folded_into_sums_and_results_count_them_once():
    t_c = 4e-5
    records = []
    for k in range(50):  # a type I bounce of grain 0 in every interval: each closes the one before
        e = episode(0, k + 0.5, k + 0.5 + t_c, (0.0, 0.0, -0.5), (0.0, 0.0, 0.4))
        records.append(record(float(k), k + 1.0, [(0, e)]))
    diagnostic = FluxEstimators()
    diagnostic.begin(fake_simulation())
    for r in records:
        diagnostic.record(r)
        assert not diagnostic._typing._closed  # nothing kept per interaction
    first, again = diagnostic.results(), diagnostic.results()
    assert first["flux_interactions"].value == again["flux_interactions"].value == 50
    gain = (kinetic((0, 0, 0.4)) - kinetic((0, 0, -0.5))) / AREA
    assert first["collision_heat_flux_per_interval"].value == pytest.approx(np.full(50, gain))
    assert again["collision_heat_flux"].value == pytest.approx(gain)
