"""The compiled pair search (``build_pairs``, single-thread and threaded kernels) finds exactly
the pairs of a brute-force search, in the list's order (sorted by first, then second grain):
in a cylinder, in a periodic box with replicas, when a range of the threaded search overflows
its share of the runs (it searches again in one range), and it reports the pairs needed when
the list is too small. The threaded kernel's index of the list (``index_pairs``) and the list of
grains near a wall (``list_near``) are what numpy finds."""
import numpy as np
import pytest

from granflow.config import load_config
from granflow.kernels.numba_backend import cell_list, kernel_source, kernel_variants, load_kernels
from granflow.kernels.records import PairIndex, PairList
from tests.conftest import CONFIGS

pytest.importorskip("numba")

SKIN = 0.4e-3  # m


def kernel(config, parallel):
    """The JIT kernel module (single-thread or threaded) of ``config``'s cell and laws."""
    return load_kernels(*kernel_source(*kernel_variants(config), parallel=parallel))


def brute_force(x, radius, replica, period):
    """(first, second) of every pair i < j of one replica closer than r_i + r_j + SKIN, nearest
    images along the periodic axes (``period`` > 0), sorted."""
    d = x[:, None, :] - x[None, :, :]
    for k in range(3):
        if period[k] > 0.0:
            d[..., k] -= period[k] * np.round(d[..., k] / period[k])
    reach = radius[:, None] + radius[None, :] + SKIN
    close = (np.einsum("ijk,ijk->ij", d, d) < reach**2) & (replica[:, None] == replica[None, :])
    first, second = np.nonzero(np.triu(close, k=1))
    return first, second


def search(module, x, radius, replica, period, capacity, blocks):
    """``build_pairs`` of grains at ``x`` (N, 3) with pair arrays (and runs) of ``capacity`` and
    ``blocks`` ranges of the search; returns (count, first, second, cells)."""
    n, replicas = len(radius), int(replica.max()) + 1
    cells = cell_list(n, replicas, capacity, blocks)
    first, second = np.empty(capacity, dtype=np.int64), np.empty(capacity, dtype=np.int64)
    cutoff = 2.0 * radius.max() + SKIN
    count = module.build_pairs(np.ascontiguousarray(x).reshape(-1), radius, SKIN, replica, replicas, cutoff, first,
                               second, cells, np.asarray(period, dtype=float), np.zeros(3))
    return count, first[:max(count, 0)], second[:max(count, 0)], cells


def cylinder_bed(rng, n=3000):
    """Grains of radii 1–2 mm scattered in a 0.1 m square, 0.03 m high (some overlapping)."""
    x = rng.uniform([0.0, 0.0, 0.0], [0.1, 0.1, 0.03], size=(n, 3))
    return x, rng.uniform(1e-3, 2e-3, n), np.zeros(n, dtype=np.int64)


@pytest.mark.parametrize("parallel", [False, True], ids=["one thread", "threads"])
def test_the_search_finds_the_brute_force_pairs_in_a_cylinder(parallel):
    module = kernel(load_config(CONFIGS / "sheikh2015.yaml"), parallel)
    x, radius, replica = cylinder_bed(np.random.default_rng(7))
    count, first, second, _ = search(module, x, radius, replica, (0.0, 0.0, 0.0), 200_000, 8 if parallel else 1)
    expected = brute_force(x, radius, replica, np.zeros(3))
    assert count == len(expected[0]) > 1000
    assert np.array_equal(first, expected[0]) and np.array_equal(second, expected[1])


@pytest.mark.parametrize("parallel", [False, True], ids=["one thread", "threads"])
def test_the_search_finds_the_nearest_images_of_each_replica_in_a_periodic_box(parallel):
    module = kernel(load_config(CONFIGS / "granular_gas.yaml"), parallel)
    rng = np.random.default_rng(11)
    side, n = 0.03, 1200
    x = rng.uniform(-0.001, side + 0.001, size=(n, 3))  # a few unwrapped positions outside the box
    radius, replica = np.full(n, 1.5e-3), np.repeat(np.arange(3), n // 3)
    count, first, second, _ = search(module, x, radius, replica, (side,) * 3, 100_000, 8 if parallel else 1)
    expected = brute_force(x, radius, replica, np.full(3, side))
    assert count == len(expected[0]) > 500
    assert np.array_equal(first, expected[0]) and np.array_equal(second, expected[1])


def test_a_range_that_overflows_its_share_is_searched_again_in_one_range():
    """A dense cluster at low x among a sparse gas: the threaded search's first range holds most
    pairs, more than its share of runs just large enough for all; the pairs are still exact."""
    module = kernel(load_config(CONFIGS / "sheikh2015.yaml"), True)
    rng = np.random.default_rng(3)
    dense = rng.uniform([0.0, 0.0, 0.0], [0.012, 0.012, 0.012], size=(400, 3))
    sparse = rng.uniform([0.02, 0.0, 0.0], [0.3, 0.3, 0.012], size=(400, 3))
    x, radius, replica = np.vstack([dense, sparse]), np.full(800, 1e-3), np.zeros(800, dtype=np.int64)
    expected = brute_force(x, radius, replica, np.zeros(3))
    needed = len(expected[0])
    count, first, second, cells = search(module, x, radius, replica, (0.0, 0.0, 0.0), needed, 8)
    assert not module.search_cells(cells, SKIN, np.zeros(3), 1, 8), "the dense range overflows its share"
    assert count == needed and np.array_equal(first, expected[0]) and np.array_equal(second, expected[1])


@pytest.mark.parametrize("parallel", [False, True], ids=["one thread", "threads"])
def test_a_list_too_small_reports_the_pairs_needed(parallel):
    module = kernel(load_config(CONFIGS / "sheikh2015.yaml"), parallel)
    x, radius, replica = cylinder_bed(np.random.default_rng(5), n=1000)
    needed = len(brute_force(x, radius, replica, np.zeros(3))[0])
    count, *_ = search(module, x, radius, replica, (0.0, 0.0, 0.0), needed - 1, 8 if parallel else 1)
    assert count == -needed


def test_the_index_gives_each_grains_pairs_in_pair_order():
    module = kernel(load_config(CONFIGS / "sheikh2015.yaml"), True)
    x, radius, replica = cylinder_bed(np.random.default_rng(9), n=2000)
    count, first, second, cells = search(module, x, radius, replica, (0.0, 0.0, 0.0), 100_000, 8)
    n = len(radius)
    index = PairIndex(np.zeros(n + 1, dtype=np.int64), np.zeros(n + 1, dtype=np.int64), np.zeros(count, dtype=np.int64))
    pairs = PairList(first, second, np.array([count, 1]), np.zeros(0), cells, np.zeros((count, 0)),
                     np.zeros(count, dtype=np.uint8), None, index)
    module.index_pairs(pairs)
    grains = np.arange(n + 1)
    assert np.array_equal(index.first_start, np.searchsorted(first, grains))
    by_second = np.argsort(second, kind="stable")  # each grain's pairs as the second grain, in pair order
    assert count > 1000 and np.array_equal(index.by_second, by_second)
    assert np.array_equal(index.second_start, np.searchsorted(second[by_second], grains))


@pytest.mark.parametrize("parallel", [False, True], ids=["one thread", "threads"])
def test_the_near_grains_are_listed_in_increasing_order(parallel):
    """Every grain's slot written (no previous count, or a dense one) and the sparse pass over
    runs of grains (a previous count below one in NEAR_RUN) list the same grains."""
    module = kernel(load_config(CONFIGS / "sheikh2015.yaml"), parallel)
    rng = np.random.default_rng(4)
    size = 10 * module.NEAR_RUN + 7  # a last run that is not whole
    for share in (0.1, 0.003):
        near = rng.random(size) < share
        for previous in (-1, 0, size):
            listed = np.full(size, -1, dtype=np.int64)
            count = module.list_near(near, listed, 1000, previous)
            assert count == near.sum() > 0
            assert np.array_equal(listed[:count], 1000 + np.flatnonzero(near))
    assert module.list_near(np.zeros(0, dtype=np.bool_), np.zeros(0, dtype=np.int64), 5, 0) == 0
