"""Milliseconds per pair-list build (``build_pairs``) of the benchmark's bed, and of its sort by cell.

usage: python3 benchmarks/pair_build.py [GRAINS] [REPEATS]   (default 1e5 grains, 5 repeats)

The bed is ``granflow bench``'s (configs/sheikh2015_friction.yaml widened to GRAINS grains at the
paper's loading), advanced 2000 steps on two threads; then the same positions are searched by the
single-thread kernel and by the threaded one on one and on two threads (medians of REPEATS builds).
"""
import statistics
import sys
import time
from pathlib import Path

import numba

from granflow.benchmark import bed_simulation, step_cost
from granflow.cli import closed_pipe_status
from granflow.kernels.numba_backend import kernel_source, kernel_variants, load_kernels

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "sheikh2015_friction.yaml"


def milliseconds(call, repeats):
    """Median wall time of ``call()`` in ms (after one untimed call)."""
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def main():
    try:
        grains = int(float(sys.argv[1])) if len(sys.argv) > 1 else 100_000
        repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    except ValueError:
        grains = repeats = 0
    if grains < 2 or repeats < 1:
        print(f"pair_build.py: usage: pair_build.py [GRAINS >= 2] [REPEATS >= 1], got {sys.argv[1:]}", file=sys.stderr)
        sys.exit(2)
    bed = bed_simulation(CONFIG, grains, ["run.settle=0", "run.threads=2"])
    step_cost(bed, 2000, 1)
    stepper, constants = bed.stepper, bed.stepper.constants
    grains_record, pairs = stepper.grains, stepper.pairs
    single = load_kernels(*kernel_source(*kernel_variants(bed.config), parallel=False))
    replicas = stepper.totals.per_replica.shape[0]
    one_block = pairs.cells._replace(block_used=pairs.cells.block_used[:1])

    def build(module, cells):
        return lambda: module.build_pairs(grains_record.position, grains_record.radius, constants.skin,
                                          grains_record.replica, replicas, constants.cutoff, pairs.first, pairs.second,
                                          cells, constants.period, constants.origin)

    found = build(stepper.kernels, pairs.cells)()
    sort = milliseconds(lambda: single.sort_by_cell(grains_record.position, grains_record.radius, grains_record.replica,
                                                    replicas, constants.cutoff, one_block, constants.period,
                                                    constants.origin), repeats)
    print(f"{grains} grains, {found} pairs ({found / grains:.2f} per grain); sort by cell {sort:.2f} ms")
    print(f"single-thread kernel: {milliseconds(build(single, one_block), repeats):.2f} ms per build")
    for threads in (1, 2):
        numba.set_num_threads(threads)
        print(f"threaded kernel on {threads} thread(s): {milliseconds(build(stepper.kernels, pairs.cells), repeats):.2f} "
              "ms per build")


if __name__ == "__main__":
    try:
        main()
    except BrokenPipeError:  # the reader closed the pipe (`... | head -3`): end quietly
        sys.exit(closed_pipe_status())
