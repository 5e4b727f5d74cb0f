"""Step-cost measurement of the paper's bed and of wider beds (used by ``granflow bench``).

Wider beds keep the paper's areal loading: the cell radius grows as √(N/40). Every figure is the
median of several repeats of a timed block of steps, after a warm-up block.
"""
import math
import statistics
import time

from granflow.config import load_config
from granflow.simulation import Simulation

PAPER_GRAINS = 40


def bed_simulation(config_path, grains, overrides=()):
    """A Simulation of the config with ``grains`` grains in a cell widened to the same loading."""
    config = load_config(config_path, overrides)
    radius = config.cell.radius * math.sqrt(grains / PAPER_GRAINS)
    config = load_config(config_path, [*overrides, f"grains.count={grains}", f"cell.radius={radius!r}"])
    return Simulation(config)


def step_cost(simulation, steps, repeats, started=False):
    """Median wall time per step in s over ``repeats`` blocks of ``steps`` steps (the integrator
    is started first unless ``started``)."""
    s = simulation
    if not started:
        s.start_integrator()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        s.advance(steps)
        times.append((time.perf_counter() - start) / steps)
    return statistics.median(times)


def bench_table(config_path, sizes=(40, 1000, 10000), repeats=5, budget=2.0, backend="numba", replicas=1):
    """Rows of (grains per replica, replicas, µs per step, steps per s, particle-steps per s);
    about ``budget`` s each. The beds are first settled onto the base (0.05 s) so the contacts
    are those of a running bed. With ``replicas`` > 1 each step advances that many beds."""
    rows = []
    for grains in sizes:
        simulation = bed_simulation(config_path, grains, ["run.settle=0", f"run.backend={backend}",
                                                          f"run.replicas={replicas}"])
        step_cost(simulation, 20, 1)  # the first steps pay one-off costs (imports, the first pair build)
        settle = step_cost(simulation, 20, 1, started=True)
        simulation.advance(min(round(0.05 / simulation.dt), int(10 * budget / settle)))
        probe = step_cost(simulation, 20, 1)
        steps = max(10, int(budget / repeats / probe))
        cost = step_cost(simulation, steps, repeats, started=True)
        rows.append((grains, replicas, cost * 1e6, 1.0 / cost, grains * replicas / cost))
    return rows


def format_table(rows, backend):
    """The rows as a fixed-width table."""
    lines = [f"{'backend':<8} {'grains':>7} {'replicas':>8} {'us/step':>10} {'steps/s':>12} {'particle-steps/s':>17}"]
    for grains, replicas, micros, rate, particle_rate in rows:
        lines.append(f"{backend:<8} {grains:>7} {replicas:>8} {micros:>10.3f} {rate:>12.0f} {particle_rate:>17.3e}")
    return "\n".join(lines)
