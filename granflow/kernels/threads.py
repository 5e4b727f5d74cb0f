"""How many threads a run's compiled kernel uses (``run.threads``).

A number is taken as given. More than one thread runs the threaded kernel
(``granflow.kernels.kernel_header``'s ``PARALLEL``), whose results are the single-thread
kernel's, bit for bit, for any thread count: every sum takes its terms in the same order
(per-pair rows summed per grain in pair order). It is numba's JIT kernel; the ahead-of-time
modules hold the single-thread kernel only.

``auto`` (the default) is every core this process may use (``available_cores``) for a run of
at least ``THREADED_FROM`` grains (all replicas together), else one thread; a sweep runs each
point on one thread, a point per core (``granflow.analysis.sweep_run``). ``THREADED_FROM`` is
where two threads start to gain on this 2-core machine (``granflow bench --threads 1,2``, the
frictional bed of ``configs/sheikh2015_friction.yaml``): at 10⁴ grains the gain is within the
machine's spread, below it the single-thread kernel is faster (3000 grains: 26 against 22 µs per
step), and at 10⁵ two threads gain 1.3–1.9× (the README's "Large beds" gives the newest figures,
``docs/benchmarks.md`` the earlier ones). Those spreads are the machine's: for spells of tens of
seconds its two virtual cores run even a compute-bound loop no faster on two threads than on
one, against 1.5–2× otherwise (``granflow.core_scaling``, which the benchmarks print beside their
figures).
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
