"""run.threads: the threaded kernel gives the single-thread kernel's results bit for bit, for any
thread count (every sum in pair order), with contact histories carried through a checkpoint;
the thread-count rules and their bad input."""
import numpy as np
import pytest

from granflow.benchmark import bed_simulation
from granflow.config import load_config
from granflow.errors import ConfigError
from granflow.io.layout import run_identity
from granflow.kernels.threads import THREADED_FROM, available_cores, resolve_threads
from granflow.simulation import Simulation
from tests.conftest import CONFIGS

numba = pytest.importorskip("numba")

FRICTION = CONFIGS / "sheikh2015_friction.yaml"


def outcome(simulation):
    """Everything a step changes: positions, velocities and spins (and ∫ω dt), the accumulators,
    the contact histories."""
    stepper = simulation.stepper
    pairs = max(0, int(stepper.pairs.counts[0]))
    return [simulation.state.coordinates.copy(), simulation.state.rates.copy(), simulation.base_work.copy(),
            simulation.dissipated.copy(), simulation.losses.copy(), stepper.pairs.first[:pairs].copy(),
            stepper.pairs.history[:pairs].copy(), stepper.grains.wall_history.copy(),
            stepper.grains.base_history.copy()]


def advanced(config, threads, steps, overrides=(), grains=600, checkpoint_at=None, radius_ratio=None):
    """The widened bed of ``config`` with ``grains`` grains after ``steps`` steps on
    ``threads``; with ``checkpoint_at``, stopped there, checkpointed and continued in a new
    simulation (the sums of the accumulators are grouped by the calls to ``advance``); with
    ``radius_ratio``, bidisperse (two species, ``bed_simulation``)."""
    make = lambda: bed_simulation(config, grains, ["run.backend=numba", f"run.threads={threads}",
                                                   "grains.initial_speed=1.0", *overrides], radius_ratio)
    simulation = make()
    simulation.start_integrator()
    simulation.advance(checkpoint_at or steps)
    if checkpoint_at is None:
        return simulation
    simulation.run_id = run_identity(simulation)  # as Simulation.run sets it
    saved = simulation._checkpoint_state(0)
    resumed = make()
    resumed.run_id = run_identity(resumed)  # 2 threads or 1: the same computation
    resumed._restore(saved)
    resumed.advance(steps - checkpoint_at)
    return resumed


def test_two_threads_give_one_thread_s_run_bit_for_bit_through_a_checkpoint():
    """The frictional bed (history, rolling on every pair type): 1 thread against 2, the second
    checkpointed half-way (the pair index is rebuilt on restore, the histories carried)."""
    one = advanced(FRICTION, 1, 700)
    one.advance(800)
    two = advanced(FRICTION, 2, 1500, checkpoint_at=700)
    assert one.stepper.threads == 1 and two.stepper.threads == 2
    assert one.stepper.neighbour_builds > 1 and np.count_nonzero(one.stepper.pairs.history) > 0
    for a, b in zip(outcome(one), outcome(two)):
        np.testing.assert_array_equal(a, b)


def test_the_gear_integrator_on_two_threads_is_one_thread_s_bit_for_bit():
    """Gear's force evaluation marks the grains near a wall itself (Verlet's pass over the
    grains does it on the threads)."""
    gear = ["integrator={type: gear, values: 5}"]
    one, two = (advanced(FRICTION, threads, 400, overrides=gear) for threads in (1, 2))
    assert two.stepper.threads == 2 and one.stepper.neighbour_builds > 1
    for a, b in zip(outcome(one), outcome(two)):
        np.testing.assert_array_equal(a, b)


@pytest.mark.validation
@pytest.mark.parametrize("config, radius_ratio", [(CONFIGS / "sheikh2015.yaml", None), (FRICTION, None),
                                                  (FRICTION, 2.0)], ids=["frictionless", "friction", "friction-species"])
def test_a_10000_grain_bed_is_the_same_on_1_2_and_all_threads(config, radius_ratio):
    """The issue's acceptance: positions after 2,000 steps on a 10^4-grain bed (and two species
    of radii 1 : 2 in equal volumes)."""
    runs = [advanced(config, threads, 2000, grains=10_000, radius_ratio=radius_ratio)
            for threads in (1, 2, available_cores())]
    for run in runs[1:]:
        for a, b in zip(outcome(runs[0]), outcome(run)):
            np.testing.assert_array_equal(a, b)


@pytest.mark.validation
def test_a_periodic_box_with_a_lid_moving_with_the_base_is_the_same_on_2_threads():
    """A frictional bed of 3000 grains in a box periodic in x and y under a lid that moves with
    the base: walls of every kind, minimum-image pairs across the periodic faces."""
    overrides = ["run.backend=numba", "grains.count=3000", "grains.radius=1.15e-3", "grains.packing=0.1",
                 "cell={type: box, size: [0.06, 0.06], periodic: [x, y], lid: {height: 0.06, moves_with_base: true}}"]
    runs = []
    for threads in (1, 2):
        simulation = Simulation(load_config(FRICTION, [*overrides, f"run.threads={threads}"]))
        simulation.start_integrator()
        simulation.advance(3000)
        runs.append(simulation)
    assert runs[1].stepper.threads == 2 and runs[0].stepper.neighbour_builds > 1
    for a, b in zip(outcome(runs[0]), outcome(runs[1])):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(runs[0].lid_work, runs[1].lid_work)
    np.testing.assert_array_equal(runs[0].stepper.grains.lid_history, runs[1].stepper.grains.lid_history)


def test_auto_is_every_core_for_a_large_bed_and_one_thread_below():
    cores = min(available_cores(), numba.config.NUMBA_NUM_THREADS)
    assert resolve_threads("auto", THREADED_FROM - 1) == 1 and resolve_threads("auto", THREADED_FROM) == cores
    assert resolve_threads(1, 10**6) == 1 and resolve_threads(available_cores(), 40) == available_cores()


@pytest.mark.parametrize("overrides, message", [
    (["run.threads=0"], "run.threads: must be >= 1"),
    (["run.threads=2", "run.backend=numpy"], "run.threads: 2 threads need the numba backend"),
    (["run.threads=100000"], "run.threads: 100000 is more than the"),
])
def test_bad_thread_counts_are_refused(overrides, message):
    with pytest.raises(ConfigError) as caught:
        Simulation(load_config(CONFIGS / "sheikh2015.yaml", overrides))
    assert str(caught.value).startswith(message)


def test_the_large_bed_config_is_a_frictional_bed_of_10_5_grains_at_50_hz():
    config = load_config(CONFIGS / "large_bed.yaml", [])
    [seeds] = config.grains.species
    assert (seeds.count, seeds.radius, config.driver.frequency) == (100_000, 1.15e-3, 50.0)
    assert config.run.threads == "auto" and config.rotating
    assert {d.name for d in config.diagnostics} >= {"heat_flux", "profiles"}
