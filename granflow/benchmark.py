"""Step-cost measurement of the paper's bed and of wider beds (used by ``granflow bench``).

Wider beds keep the paper's areal loading: the cell radius grows as √(N/40). A bidisperse bed
(``radius_ratio``) of the same count mixes the config's grains with grains ``radius_ratio`` times
larger (same density), in equal volumes, in a cell widened to the same solid volume per base
area. Every figure is the median of several repeats of a timed block of steps, after a warm-up
block.
"""
import math
import statistics
import time

from granflow.config import load_config
from granflow.errors import InputError
from granflow.simulation import Simulation

PAPER_GRAINS = 40


def bed_simulation(config_path, grains, overrides=(), radius_ratio=None):
    """A Simulation of the (one-species) config with ``grains`` grains in a cell widened to the
    same loading; bidisperse with ``radius_ratio`` (module docstring)."""
    config = load_config(config_path, overrides)
    if len(config.grains.species) != 1:
        raise InputError(f"--config: {config_path} has {len(config.grains.species)} species; the benchmark widens "
                         "a one-species bed (and --radius-ratio makes a bidisperse bed of it)")
    if config.cell.name != "cylinder":
        raise InputError(f"--config: {config_path} has a {config.cell.name} cell; the benchmark widens the cylinder "
                         "of a one-species bed")
    if radius_ratio is None:
        radius = config.cell.radius * math.sqrt(grains / PAPER_GRAINS)
        return Simulation(load_config(config_path, [*overrides, f"grains.count={grains}", f"cell.radius={radius!r}"]))
    small = config.grains.species[0]
    large = round(grains / (1.0 + radius_ratio**3))  # equal volumes of the two species
    volume = (grains - large) + large * radius_ratio**3  # in small-grain volumes
    cell_radius = config.cell.radius * math.sqrt(volume / PAPER_GRAINS)
    radius, mass = small.reference_radius, small.reference_mass
    species = (f"[{{name: small, count: {grains - large}, radius: {radius!r}, mass: {mass!r}}}, "
               f"{{name: large, count: {large}, radius: {radius * radius_ratio!r}, mass: {mass * radius_ratio**3!r}}}]")
    return Simulation(load_config(config_path, [*overrides, f"grains={species}", f"cell.radius={cell_radius!r}"]))


def step_cost(simulation, steps, repeats, started=False):
    """Median wall time per step in s over ``repeats`` blocks of ``steps`` steps (the integrator
    is started first unless ``started``). On the lammps backend, the time inside LAMMPS' runs
    (``LammpsStepper.run_seconds``): its steps, not granflow's reading of the state after each
    block (one force evaluation in numpy, which a run does once per output interval)."""
    s = simulation
    if not started:
        s.start_integrator()
    clock = (lambda: s.stepper.run_seconds) if s.backend == "lammps" else time.perf_counter
    times = []
    for _ in range(repeats):
        start = clock()
        s.advance(steps)
        times.append((clock() - start) / steps)
    return statistics.median(times)


def bench_table(config_path, sizes=(40, 1000, 10000), repeats=5, budget=2.0, backend="numba", replicas=1,
                radius_ratio=None, threads=(1,)):
    """Rows of (grains per replica, replicas, threads, µs per step, steps per s, particle-steps
    per s); about ``budget`` s each. The beds are first settled onto the base (0.05 s, or what
    ten budgets allow) so the contacts are those of a running bed; each thread count of
    ``threads`` (``run.threads``; the numba backend's) is timed on the same settled bed, one
    after the other in turn, each figure the median of its ``repeats`` blocks. With ``replicas``
    > 1 each step advances that many beds; with ``radius_ratio`` the beds are bidisperse
    (``bed_simulation``). On ``lammps`` the threads column is LAMMPS' MPI ranks (``mpirun -n K
    granflow bench --backends lammps``), and the bed runs without diagnostics or checkpoints."""
    rows = []
    own = ["output.checkpoint_interval=null", "diagnostics=[]"] if backend == "lammps" else []
    agreed = unchanged
    if backend == "lammps":  # every rank takes the steps rank 0 chose from its timings
        from granflow.lammps.library import as_rank_zero as agreed
    for grains in sizes:
        beds, steps = settled_beds(config_path, grains, threads, [f"run.backend={backend}", f"run.replicas={replicas}",
                                                                  *own], radius_ratio, budget, repeats, agreed)
        costs = {count: [] for count in threads}
        for _ in range(repeats):  # alternating: a slower spell of the machine hits every thread count
            for count, bed in zip(threads, beds):
                costs[count].append(step_cost(bed, steps, 1, started=True))
        for count, bed in zip(threads, beds):
            cost = statistics.median(costs[count])
            workers = bed.stepper.ranks if backend == "lammps" else count
            rows.append((grains, replicas, workers, cost * 1e6, 1.0 / cost, grains * replicas / cost))
    return rows


def unchanged(value):
    """The value a single process agrees on: its own (``settled_beds``' ``agreed``)."""
    return value


def settled_beds(config_path, grains, threads, overrides=(), radius_ratio=None, budget=2.0, blocks=5,
                 agreed=unchanged):
    """One ``bed_simulation`` of ``grains`` grains per thread count of ``threads`` (``run.threads``),
    started and settled onto the base together (0.05 s, or what ten ``budget`` s allow): the same
    steps, so the beds stay the same whatever their threads. Returns (the beds, the steps of a
    timed block: a ``blocks``-th of ``budget`` s). ``agreed`` makes every MPI rank take rank 0's
    step counts (``bench_table``)."""
    beds = [bed_simulation(config_path, grains, ["run.settle=0", *overrides, f"run.threads={count}"], radius_ratio)
            for count in threads]
    for bed in beds:
        step_cost(bed, 20, 1)  # the first steps pay one-off costs (imports, compiling, the first pair build)
    settle = step_cost(beds[-1], 20, 1, started=True)
    settling = agreed(min(round(0.05 / beds[-1].dt), int(10 * budget / settle)))
    for bed in beds:
        bed.advance(settling)
    return beds, agreed(max(10, int(budget / blocks / step_cost(beds[-1], 20, 1, started=True))))


def format_table(rows, backend):
    """The rows as a fixed-width table."""
    lines = [f"{'backend':<8} {'grains':>7} {'replicas':>8} {'threads':>7} {'us/step':>10} {'steps/s':>12} "
             f"{'particle-steps/s':>17}"]
    for grains, replicas, threads, micros, rate, particle_rate in rows:
        lines.append(f"{backend:<8} {grains:>7} {replicas:>8} {threads:>7} {micros:>10.3f} {rate:>12.0f} "
                     f"{particle_rate:>17.3e}")
    return "\n".join(lines)
