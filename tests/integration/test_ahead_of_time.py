"""The ahead-of-time kernel: built from the JIT kernel, the same results bit for bit, loaded
without importing numba; a failed build warns once and leaves the JIT kernel running."""
import subprocess
import sys
import warnings

import numpy as np
import pytest

from granflow.kernels import ahead_of_time
from granflow.kernels.numba_backend import kernel_source, kernel_variants, load_kernels
from granflow.simulation import Simulation
from tests.integration.test_backends import advance, bed_on_the_base
from tests.integration.test_species_bed import bidisperse, lowered_onto_the_base
from tests.integration.test_species_laws import mixed_laws

pytest.importorskip("numba")


@pytest.fixture(autouse=True)
def builds_on(monkeypatch):
    """The suite turns the builds off (tests/conftest.py); these tests are about them."""
    monkeypatch.setenv(ahead_of_time.BUILD_SWITCH, "1")


def kernel_keys(simulation):
    source, digest = kernel_source(*kernel_variants(simulation.config))
    key = simulation.integrator.kernel
    reason = ahead_of_time.build_failure(digest, key)
    if reason is not None:  # e.g. no C compiler on this machine: runs use the JIT kernel
        pytest.skip(f"the ahead-of-time kernel cannot be built here: {reason}")
    return source, digest, key


def ahead_of_time_equals_jit(bed):
    """Runs of ``bed()`` (a numba Simulation, built with builds on) on its ahead-of-time module
    and on its JIT kernel: 10,000 steps, the same bit for bit."""
    runs = []
    for build in ("ahead_of_time", "jit"):
        simulation = bed()
        source, digest, key = kernel_keys(simulation)
        compiled = ahead_of_time.load(digest, key)
        assert compiled is not None, "the first run with these laws builds the ahead-of-time module"
        simulation.stepper.kernels = compiled if build == "ahead_of_time" else load_kernels(source, digest)
        runs.append(advance(simulation, 10_000))
    aot, jit = runs
    assert aot.stepper.kernels.__name__.startswith("granflow_aot_")
    assert np.array_equal(aot.state.position, jit.state.position)
    assert np.array_equal(aot.state.velocity, jit.state.velocity)
    assert np.array_equal(aot.base_work, jit.base_work) and aot.dissipated.sum() > 0


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
def test_ahead_of_time_kernel_equals_the_jit_kernel(load_paper, integrator):
    ahead_of_time_equals_jit(lambda: bed_on_the_base(load_paper, "numba", "kuwabara_kono", integrator))


def test_ahead_of_time_kernel_of_species_pairs_of_other_laws_equals_the_jit_kernel(load_paper):
    """Its entry points take the same records; only the generated dispatch differs."""
    ahead_of_time_equals_jit(lambda: lowered_onto_the_base(Simulation(bidisperse(load_paper, "numba", "run.settle=0",
                                                                                 *mixed_laws(False)))))


def test_runs_load_it_without_numba(paper_config_path):
    from granflow.config import load_config

    kernel_keys(Simulation(load_config(paper_config_path, ["run.backend=numba"])))  # built, or skip
    code = ("import sys; from granflow.config import load_config; from granflow.simulation import Simulation; "
            f"s = Simulation(load_config({str(paper_config_path)!r}, ['run.backend=numba'])); "
            "print(s.backend, s.stepper.kernels.__name__.split('_')[1], 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["numba", "aot", "False"]


def test_a_failed_build_warns_once(monkeypatch, tmp_path):
    monkeypatch.setenv("GRANFLOW_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(ahead_of_time, "build", lambda kernels, digest, key: "CompileError: no C compiler")
    with pytest.warns(UserWarning, match="could not build the ahead-of-time kernel .CompileError: no C compiler"):
        ahead_of_time.build_once(None, "0123456789abcdef", "verlet")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ahead_of_time.build_once(None, "0123456789abcdef", "verlet")  # the marker stops a retry
    assert list(tmp_path.glob("kernels/*.failed"))


def test_the_switch_turns_builds_off_and_rejects_other_values(monkeypatch):
    from granflow.errors import ConfigError

    monkeypatch.setenv(ahead_of_time.BUILD_SWITCH, "0")
    assert not ahead_of_time.builds_enabled()
    monkeypatch.setenv(ahead_of_time.BUILD_SWITCH, "yes")
    with pytest.raises(ConfigError, match=r"GRANFLOW_AHEAD_OF_TIME: must be 0 or 1, got 'yes'"):
        ahead_of_time.builds_enabled()
