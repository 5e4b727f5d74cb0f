"""How many threads a run's compiled kernel uses (``run.threads``).

``auto`` (the default) is every core this process may run on (its CPU affinity) for a bed of at
least ``PARALLEL_MIN_GRAINS`` grains, and one thread below that (the 40-grain bed loses more to
starting threads every step than it gains); a sweep runs its points with ``auto`` as one thread
(``granflow.analysis.sweep_run.run_point``: it already runs a point per core). A number is taken
as given. More than one thread runs the threaded kernel (``granflow.kernels.kernel_header``'s
``PARALLEL``), whose results are the single-thread kernel's, bit for bit, for any thread count:
every sum takes its terms in the same order (per-pair rows summed per grain in pair order). It
is numba's JIT kernel; the ahead-of-time modules hold the single-thread kernel only.
"""
import os

from granflow.errors import ConfigError

PARALLEL_MIN_GRAINS = 4096
"""Smallest bed that ``run.threads: auto`` gives more than one thread."""


def available_cores():
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def resolve_threads(setting, grains):
    """The threads a run of ``grains`` grains (all replicas) uses for ``run.threads`` =
    ``setting`` ("auto" or a count); a ConfigError for more than numba can start here."""
    if setting == "auto":
        if grains < PARALLEL_MIN_GRAINS:
            return 1
        return available_cores()
    import numba

    if setting > numba.config.NUMBA_NUM_THREADS:
        raise ConfigError("run.threads", f"{setting} is more than the {numba.config.NUMBA_NUM_THREADS} threads numba "
                                         "can start on this machine (NUMBA_NUM_THREADS)")
    return setting
