"""How many threads a run's compiled kernel uses (``run.threads``).

A number is taken as given. More than one thread runs the threaded kernel
(``granflow.kernels.kernel_header``'s ``PARALLEL``), whose results are the single-thread
kernel's, bit for bit, for any thread count: every sum takes its terms in the same order
(per-pair rows summed per grain in pair order). It is numba's JIT kernel; the ahead-of-time
modules hold the single-thread kernel only.

``auto`` (the default) is every core this process may use (``available_cores``) for a run of
at least ``THREADED_FROM`` grains (all replicas together), else one thread; a sweep runs each
point on one thread, a point per core (``granflow.analysis.sweep_run``). On this 2-core machine
(``granflow bench --threads 1,2``, the frictional bed of ``configs/sheikh2015_friction.yaml``):
10⁵ grains take 0.87–1.18 ms per step on two threads against 1.36–1.88 ms on one (1.5–1.6×);
at 10⁴ grains the gain is within the machine's spread (62–68 against 84 µs, but slower in some
processes), and below it the single-thread kernel is faster (3000 grains: 26 against 22 µs).
Those spreads are the machine's: for spells of tens of seconds its two virtual cores run even a
compute-bound loop 0.9× as fast on two threads as on one, against 1.65× otherwise
(``granflow.core_scaling``, which the benchmarks print beside their figures).

Those figures set two threads against the single-thread kernel as it was before it stopped
combining and zeroing every grain's force sums each step: it was then 1.4–2.3× slower than the
threaded kernel on one thread from 10⁴ grains, so much of the gain was the kernel, not the
second thread. Since then it is the faster one-thread kernel at every size measured
(``benchmarks/kernel_forms.py``: 0.72× the threaded kernel's time on one thread at 3000 grains,
0.88–0.92× at 10⁴ and 10⁵), and one-thread runs keep it. After both kernels stopped writing every
grain's free fall each step, 10⁵ grains took 0.80–0.86 ms per step on two threads against
1.07–1.43 ms on one (1.34–1.66×, the higher one-thread figure measured after the two-thread one
in the same process).
"""
import os

from granflow.errors import ConfigError


def available_cores():
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


THREADED_FROM = 50_000
"""Grains from which ``auto`` runs the threaded kernel (module docstring)."""


def resolve_threads(setting, grains):
    """The threads a run of ``grains`` grains uses for ``run.threads`` = ``setting`` ("auto" or a
    count); a ConfigError for more than numba can start here."""
    if setting == "auto" and grains < THREADED_FROM:
        return 1  # without importing numba: a one-thread run may load the ahead-of-time kernel
    import numba

    if setting == "auto":
        return min(available_cores(), numba.config.NUMBA_NUM_THREADS)

    if setting > numba.config.NUMBA_NUM_THREADS:
        raise ConfigError("run.threads", f"{setting} is more than the {numba.config.NUMBA_NUM_THREADS} threads numba "
                                         "can start on this machine (NUMBA_NUM_THREADS)")
    return setting
