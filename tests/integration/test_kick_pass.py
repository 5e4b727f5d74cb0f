"""The velocity-Verlet pass's free-fall form (``kick_drift_grains``: every grain kicked with
free fall's accelerations, the grains listed as forced put back and kicked with theirs) gives
the positions, velocities, predicted velocities and moved count of the pass that reads every
acceleration, bit for bit, for positions and rotations; with more listed grains than its stash
holds it takes that pass."""
import numpy as np
import pytest

from granflow.config import load_config
from granflow.kernels.records import FALL_GRAINS
from tests.conftest import CONFIGS
from tests.integration.test_pair_search import kernel

pytest.importorskip("numba")

GRAVITY = 9.81  # m/s²
DT = 2e-6  # s


def free_fall_bed(rng, n, forced):
    """(x, v, a) flat as the kernel's (3N positions, then 3N rotations): free fall but for the
    ``forced`` grains, which get other accelerations; and positions at the last pair build
    (some elements moved past the limit, some of them forced)."""
    x, v = rng.normal(size=6 * n), rng.normal(size=6 * n)
    a = np.concatenate([np.tile([0.0, 0.0, 0.0 - GRAVITY], n), np.zeros(3 * n)])
    for g in forced:
        a[3 * g:3 * g + 3] = rng.normal(scale=1e3, size=3)
        a[3 * (n + g):3 * (n + g) + 3] = rng.normal(scale=1e4, size=3)
    reference = x[:3 * n] + rng.normal(scale=1e-5, size=3 * n)
    return x, v, a, reference


@pytest.mark.parametrize("parallel", [False, True], ids=["one thread", "threads"])
@pytest.mark.parametrize("finish", [0.0, 0.5 * DT], ids=["first step", "later step"])
def test_the_free_fall_pass_gives_the_full_pass_numbers(parallel, finish):
    module = kernel(load_config(CONFIGS / "sheikh2015_friction.yaml"), parallel)
    rng = np.random.default_rng(7)
    n = 7 * FALL_GRAINS + 5  # a last run that is not whole
    listed = np.sort(rng.choice(n, 9, replace=False))
    fall = np.array([[0.0, 0.0, 0.0 - GRAVITY] * FALL_GRAINS, [0.0] * 3 * FALL_GRAINS])
    limit2 = (0.8e-5) ** 2
    results = {}
    for name, count, rows in (("full", -1, 16), ("free fall", len(listed), 16), ("too many", len(listed), 8)):
        x, v, a, reference = free_fall_bed(np.random.default_rng(3), n, listed)
        v_pred = np.full(6 * n, np.nan)
        p = 3 * n
        far = module.kick_drift_grains((x[:p], v[:p], a[:p], v_pred[:p]), (x[p:], v[p:], a[p:], v_pred[p:]),
                                       reference, limit2, finish, DT, (listed, count), fall, np.zeros((rows, 12)))
        results[name] = (far, x, v, v_pred)
    far = results["full"][0]
    assert 0 < far < 3 * n
    for name in ("free fall", "too many"):
        assert results[name][0] == far
        for got, expected in zip(results[name][1:], results["full"][1:]):
            assert np.array_equal(got, expected), name
