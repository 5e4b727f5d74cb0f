"""How many threads a run's compiled kernel uses (``run.threads``), and which kernel.

A number is taken as given. The threaded kernel (``granflow.kernels.kernel_header``'s
``PARALLEL``) runs every run on more than one thread, and every run of at least
``THREADED_KERNEL_FROM`` grains (all replicas together) on any number, one included. Its results
are the single-thread kernel's, bit for bit, for any thread count: every sum takes its terms in
the same order (per-pair rows summed per grain in pair order). It is numba's JIT kernel; the
ahead-of-time modules hold the single-thread kernel only.

The threaded kernel is the faster one on one thread too, from a few thousand grains: its passes
over the grains read and write fewer arrays (no per-grain force sums to zero and combine every
step). Alternating in one process on the same frictional bed of ``configs/sheikh2015_friction.yaml``
(``benchmarks/kernel_forms.py``), the single-thread kernel takes 1.0–1.1× the threaded kernel's
time on one thread at 3000 grains, 1.07–1.36× at 5000, 1.43× at 10⁴, 1.77× at 3·10⁴ and 1.3–2.3×
at 10⁵ (frictionless 2.6×), but 0.4–0.7× at 1000.

``auto`` (the default) is every core this process may use (``available_cores``) for a run of
at least ``THREADED_FROM`` grains, else one thread; a sweep runs each point on one thread, a
point per core (``granflow.analysis.sweep_run``). The second thread's gain is small on this
2-core machine (1.17–1.31× at 10⁵ grains, the threaded kernel on two threads against one:
``granflow bench --threads 1,2``), and it varies with the machine's spells: for tens of seconds its
two virtual cores run even a compute-bound loop 0.9× as fast on two threads as on one, against
1.65× otherwise (``granflow.core_scaling``, which the benchmarks print beside their figures).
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
"""Grains from which ``auto`` runs on every core (module docstring)."""

THREADED_KERNEL_FROM = 5000
"""Grains from which a run on one thread takes the threaded kernel too (module docstring)."""


def uses_threaded_kernel(threads, grains):
    """Whether a run of ``grains`` grains (all replicas) on ``threads`` threads takes the
    threaded kernel."""
    return threads > 1 or grains >= THREADED_KERNEL_FROM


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
