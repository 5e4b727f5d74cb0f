"""Whether this machine's cores give their throughput now: a compute-bound reference loop timed on
one thread and on several, printed by the benchmarks beside their thread and rank timings
(``granflow bench --threads``, ``benchmarks/compare_lammps_large.sh``).

On a virtual machine the cores may be shared with other guests. On the 2-core development
machine this loop, in one process, ran 1.65× as fast on two threads as on one for 14 s, then
0.90× for the next 26 s. Timings of several threads or MPI ranks taken while the scaling is well
below the thread count measure the host, not the code.

usage: ``python -m granflow.core_scaling [THREADS]`` prints the scaling on THREADS threads
(default: every core this process may use).
"""
import statistics
import sys
import time

import numba
import numpy as np
from numba import njit, prange

SLICE = 4096
"""Doubles per thread (32 kB: in each core's own cache, so the loop measures the cores, not memory)."""
PASSES = 2000
"""Passes over each slice per timing: about 20 ms on one thread of the development machine."""


@njit(parallel=True, cache=True)
def _reference_loop(work, slices, passes):
    """``passes`` multiply-adds over each of ``slices`` slices of ``work``, one slice per
    iteration of the parallel loop."""
    for s in prange(slices):
        part = work[s * SLICE:(s + 1) * SLICE]
        for _ in range(passes):
            for i in range(SLICE):
                part[i] = part[i] * 0.999999 + 1e-7


def core_scaling(threads, rounds=3):
    """How many times as fast ``threads`` threads run the reference loop as one thread does (the
    same work; medians of ``rounds`` alternating timings of each; at best ``threads``)."""
    previous = numba.get_num_threads()
    work = np.ones(SLICE * threads)
    _reference_loop(work, threads, 1)  # compiled (or loaded) before the timings
    one, many = [], []
    try:
        for _ in range(rounds):
            for count, times in ((1, one), (threads, many)):
                numba.set_num_threads(count)
                start = time.perf_counter()
                _reference_loop(work, threads, PASSES)
                times.append(time.perf_counter() - start)
    finally:
        numba.set_num_threads(previous)
    return statistics.median(one) / statistics.median(many)


def describe(threads, when):
    """One line for a benchmark's output: the scaling on ``threads`` threads, measured ``when``."""
    return (f"cores ({when}): {threads} threads ran a compute-bound reference loop {core_scaling(threads):.2f}x as "
            f"fast as one (granflow.core_scaling; well below {threads}, the cores were shared with other work and "
            f"timings on several threads measure that)")


if __name__ == "__main__":
    from granflow.kernels.threads import available_cores

    limit = numba.config.NUMBA_NUM_THREADS
    count = sys.argv[1] if len(sys.argv) > 1 else str(min(available_cores(), limit))
    if not count.isdigit() or not 1 <= int(count) <= limit:
        print(f"granflow.core_scaling: THREADS must be an integer from 1 to {limit} (NUMBA_NUM_THREADS), got "
              f"{count!r}", file=sys.stderr)
        sys.exit(2)
    print(f"{core_scaling(int(count)):.2f}")
