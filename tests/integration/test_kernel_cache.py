"""A threaded kernel's function loaded from numba's cache runs, whichever process compiled it.

numba's cached copy of a function starts numba's threads on loading only if the function's
threaded loops were compiled in the same process as the function itself: compiled against
callees that were loaded from the cache, it does not, and its first call jumps to a null
address (numba issue 8578). ``load_kernels`` starts the threads of every threaded module. The
sequence that crashed: one process caches the pair search's threaded parts, the next compiles
``build_pairs`` on top of them, the third loads ``build_pairs`` and calls it."""
import os
import subprocess
import sys

import pytest

from tests.conftest import CONFIGS, ROOT

pytest.importorskip("numba")

PREAMBLE = f"""
import numpy as np
from granflow.config import load_config
from granflow.kernels.numba_backend import cell_list, kernel_source, kernel_variants, load_kernels
module = load_kernels(*kernel_source(*kernel_variants(load_config({str(CONFIGS / "sheikh2015.yaml")!r})), parallel=True))
n, capacity = 1000, 20_000
x, radius, replica = np.random.default_rng(1).uniform(0.0, 0.02, size=3 * n), np.full(n, 1e-3), np.zeros(n, dtype=np.int64)
first, second, cells = np.empty(capacity, dtype=np.int64), np.empty(capacity, dtype=np.int64), cell_list(n, 1, capacity, 4)
skin, cutoff, period = 1e-4, 2.1e-3, np.zeros(3)
"""

THREADED_PARTS = PREAMBLE + """
module.sort_by_cell(x, radius, replica, 1, cutoff, cells, period, period)
assert module.search_cells(cells, skin, period, 1, 4)
print(module.lay_out_pairs(cells, first, second))
"""

SEARCH = PREAMBLE + """
print(module.build_pairs(x, radius, skin, replica, 1, cutoff, first, second, cells, period, period))
"""


def python(code, cache):
    """Run ``code`` in a new interpreter with the kernel cache ``cache``; its output."""
    environment = dict(os.environ, GRANFLOW_CACHE_DIR=str(cache))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=environment,
                          timeout=600)
    assert done.returncode == 0, f"exit {done.returncode}: {done.stderr[-2000:]}"
    return done.stdout.strip()


def test_the_pair_search_compiled_on_cached_threaded_parts_runs_from_the_cache(tmp_path):
    pairs = python(THREADED_PARTS, tmp_path)
    assert int(pairs) > 100
    assert python(SEARCH, tmp_path) == pairs  # compiled here, on the cached parts
    assert python(SEARCH, tmp_path) == pairs  # loaded from the cache
