"""µs per step of the single-thread kernel against the threaded kernel on one thread, on the same bed.

usage: python3 benchmarks/kernel_forms.py [SIZES] [ROUNDS] [CONFIG]
       (default 1e3,3e3,5e3,1e4,3e4,1e5 grains, 8 rounds, configs/sheikh2015_friction.yaml)

For each size, two beds of ``granflow bench``'s kind (CONFIG widened to the size at the paper's
loading) are made from the same seed, one on each kernel (``run.threads`` 1 and 2: the
single-thread kernel and the threaded one, ``granflow.kernels.threads``), and settled for the same
10,000 steps; then blocks of about 0.3 s of steps alternate between them ROUNDS times in this one
process, numba held at one thread, so a slower spell of the machine hits both. Prints the medians
and bests and the ratio of the medians: above 1, the threaded kernel would be the faster one-thread
kernel.
"""
import statistics
import sys
from pathlib import Path

import numba

from granflow.benchmark import bed_simulation, step_cost
from granflow.cli import closed_pipe_status
from granflow.errors import InputError

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "sheikh2015_friction.yaml"
SETTLE = 10_000
"""Steps each bed is advanced before the timings."""


def beds(config, grains):
    """{kernel: settled bed} of ``grains`` grains for the two kernels, with numba on one thread."""
    made = {}
    for form, threads in (("single-thread kernel", 1), ("threaded kernel, 1 thread", 2)):
        made[form] = bed_simulation(config, grains, ["run.settle=0", f"run.threads={threads}"])
        step_cost(made[form], 20, 1)  # compiles (or loads) the kernel, starts the integrator
    made["threaded kernel, 1 thread"].stepper.threads = 1  # it no longer sets numba's count, held here at one
    numba.set_num_threads(1)
    for bed in made.values():
        bed.advance(SETTLE)
    return made


def main():
    try:
        sizes = [int(float(size)) for size in (sys.argv[1] if len(sys.argv) > 1 else "1e3,3e3,5e3,1e4,3e4,1e5").split(",")]
        rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    except ValueError:
        sizes, rounds = [], 0
    config = Path(sys.argv[3]) if len(sys.argv) > 3 else CONFIG
    if not sizes or min(sizes) < 2 or rounds < 1 or not config.is_file():
        print(f"kernel_forms.py: usage: kernel_forms.py [SIZES >= 2, comma-separated] [ROUNDS >= 1] [CONFIG file], "
              f"got {sys.argv[1:]}", file=sys.stderr)
        sys.exit(2)
    print(config.name)
    for grains in sizes:
        try:
            made = beds(config, grains)
        except InputError as exc:  # a config the benchmark cannot widen, or not a valid one
            print(f"kernel_forms.py: {exc}", file=sys.stderr)
            sys.exit(2)
        steps = max(20, int(0.3 / step_cost(made["single-thread kernel"], 20, 1, started=True)))
        costs = {form: [] for form in made}
        for _ in range(rounds):
            for form, bed in made.items():
                costs[form].append(1e6 * step_cost(bed, steps, 1, started=True))
        medians = {form: statistics.median(times) for form, times in costs.items()}
        ratio = medians["single-thread kernel"] / medians["threaded kernel, 1 thread"]
        print(f"{grains:>8} grains: " + "   ".join(f"{form} {medians[form]:.1f} µs (best {min(costs[form]):.1f})"
                                                    for form in made) + f"   single / threaded {ratio:.2f}", flush=True)


if __name__ == "__main__":
    try:
        main()
    except BrokenPipeError:  # the reader closed the pipe (`... | head -3`): end quietly
        sys.exit(closed_pipe_status())
