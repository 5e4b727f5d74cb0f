"""How many threads a run's compiled kernel uses (``run.threads``).

A number is taken as given. More than one thread runs the threaded kernel
(``granflow.kernels.kernel_header``'s ``PARALLEL``), whose results are the single-thread
kernel's, bit for bit, for any thread count: every sum takes its terms in the same order
(per-pair rows summed per grain in pair order). It is numba's JIT kernel; the ahead-of-time
modules hold the single-thread kernel only.

``auto`` (the default) is one thread, for now: the threaded kernel is not yet faster than the
single-thread one (on this 2-core machine, 10⁵ frictional grains: 2.1–3.8 ms per step on one
thread against 3.6–4.9 ms on two; its per-pair rows and per-grain passes move more memory than
the single-thread kernel's fused loop saves by splitting the work). When it is, ``auto`` becomes
the cores this process may use (``available_cores``) for large beds.
"""
import os

from granflow.errors import ConfigError


def available_cores():
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def resolve_threads(setting):
    """The threads a run uses for ``run.threads`` = ``setting`` ("auto" or a count); a
    ConfigError for more than numba can start here."""
    if setting == "auto":
        return 1
    import numba

    if setting > numba.config.NUMBA_NUM_THREADS:
        raise ConfigError("run.threads", f"{setting} is more than the {numba.config.NUMBA_NUM_THREADS} threads numba "
                                         "can start on this machine (NUMBA_NUM_THREADS)")
    return setting
