"""Grain insertion into the cell, and the pair search (the numpy reference's Verlet list)."""
import math

import attrs
import numpy as np

from granflow.cells.base import check_lid_fits, grain_volume
from granflow.errors import ConfigError
from granflow.kernels.contact_geometry import minimum_image

_INSERTION_ATTEMPTS = 2000


def initial_bed(config, seed):
    """The bed a run with ``seed`` starts from: positions (m) and velocities (m/s), (N, 3) each,
    then radii (m), masses (kg) and species indices, (N,) each. Radii are drawn first
    (``config.grains.draw``), then the grains inserted into the cell (``insert_grains``, for the
    driver's stroke and its base's height at t = 0), then their velocities drawn (Gaussian
    components of RMS speed ``initial_speed`` per species), all from one generator."""
    grains, cell, rng = config.grains, config.cell, np.random.default_rng(seed)
    radius, mass, species = grains.draw(rng)
    cell.check(float(radius.max()), 2.0 * float(radius.max()) + config.run.skin * float(radius.min()),
               grains.key(int(species[np.argmax(radius)]), "radius"))
    driver = config.driver
    position = insert_grains(radius, cell, driver.stroke, driver.scalar_motion(0.0)[0], grains.packing, rng)
    scale = grains.per_grain("initial_speed")[:, None] / math.sqrt(3.0)
    return position, rng.normal(scale=scale, size=(grains.count, 3)), radius, mass, species


def insert_grains(radius, cell, stroke, start, packing, rng):
    """Random non-overlapping centres (m), shape (N, 3), for grains of radii ``radius`` (m, (N,))
    in ``cell`` (a ``granflow.cells.Cell``) above the top ``stroke`` (m) of the base's stroke,
    or, under a lid that moves with the base, above the base where it is at the start, at height
    ``start`` (m): the space between base and lid is then ``lid.height`` at every phase.

    In an open cell the grains are inserted into a column of ``cell.column_height`` (at solid
    fraction ``packing``); under a lid, into the whole space below it, and in a cell without a
    floor, into the whole box (``cell.insertion_height``). Grains are placed one at a time, largest first,
    by rejection sampling from ``rng`` (a numpy Generator), so the same seed gives the same bed.
    Placed grains are binned in cubes of side 2 r_max, so a candidate is tested against its 27
    neighbouring cubes only (O(N) insertion for a bounded size ratio).
    """
    count, largest = len(radius), float(radius.max())
    _, draw = cell.lateral(largest)
    moving_lid = cell.lid is not None and cell.lid.moves_with_base
    floor = start if moving_lid else stroke  # (0 for a cell without a base: its driver is static)
    top, fill = cell.insertion_height(floor, stroke)
    if cell.lid is not None:
        check_lid_fits(cell, grain_volume(radius), largest, floor, stroke)
    height = top - floor - 2.0 * largest if fill else cell.column_height(radius, packing)
    side = 2.0 * largest
    placed = np.empty((count, 3))
    bins = {}
    for placed_so_far, n in enumerate(np.argsort(-radius, kind="stable")):
        r = float(radius[n])
        for _ in range(_INSERTION_ATTEMPTS):
            x, y = draw(r, rng)
            candidate = (x, y, floor + r + height * rng.random())
            key = tuple(int(np.floor(c / side)) for c in candidate)
            if all(_clear(placed, radius, bins.get((key[0] + a, key[1] + b, key[2] + c), ()), candidate, r)
                   for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)):
                placed[n] = candidate
                bins.setdefault(key, []).append(n)
                break
        else:
            raise ConfigError("grains.packing", f"could not insert grain {placed_so_far + 1} of {count} without "
                                                f"overlap; lower grains.packing (now {packing})")
    return placed


def _clear(placed, radius, neighbours, candidate, r):
    """Whether a grain of radius ``r`` (m) at ``candidate`` clears every grain in ``neighbours``."""
    return all((placed[k, 0] - candidate[0]) ** 2 + (placed[k, 1] - candidate[1]) ** 2
               + (placed[k, 2] - candidate[2]) ** 2 >= (r + radius[k]) ** 2 for k in neighbours)


@attrs.define(eq=False)
class NeighbourList:
    """Verlet list: all grain pairs closer than their own reach r_i + r_j + skin (found by a
    search to the largest pair's 2 r_max + skin), rebuilt when a grain has moved along some axis
    by more than (skin/2)/√3 since the last build. Then no grain has moved more than skin/2 in
    all (so no contact can be missed); the per-axis test is what the compiled kernel evaluates in
    its vectorised integration loop, and both backends use it."""

    reach: float
    """2 r_max, m."""
    skin: float
    """m."""
    group_size: int = None
    """Grains per replica: pairs only form within consecutive blocks of this many (None: one block)."""
    first: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    second: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    reference: np.ndarray = None
    builds: int = 0
    radius: np.ndarray = None
    """The grains' radii (m) when they differ (each pair then keeps its own reach); None: all 2 r."""
    periods: tuple = (0.0, 0.0, 0.0)
    """The cell's period along x, y, z (m; 0: not periodic): pairs are then found between nearest
    images (``granflow.kernels.contact_geometry.minimum_image``)."""
    origin: tuple = (0.0, 0.0, 0.0)
    """The low corner of the periodic box (m)."""

    def pairs(self, position):
        """(first, second) index arrays of candidate pairs for these positions."""
        if self.reference is None or self._moved_too_far(position):
            self._build(position)
        return self.first, self.second

    @property
    def axis_limit2(self):
        """The squared displacement along one axis (m²) beyond which the list is rebuilt."""
        return (0.5 * self.skin) ** 2 / 3.0

    def displacement(self, position, first, second):
        """x_first − x_second (m, (P, 3)), between nearest images along the periodic axes."""
        d = position[first] - position[second]
        for k, period in enumerate(self.periods):
            if period > 0.0:
                d[:, k] = minimum_image(d[:, k], period)
        return d

    def _wrapped(self, position):
        """Positions shifted by whole periods into the periodic box [origin, origin + period)
        along its periodic axes (the tree's domain)."""
        wrapped = position.copy()
        for k, period in enumerate(self.periods):
            if period > 0.0:
                u = position[:, k] - self.origin[k]
                u = u - period * np.floor(u / period)
                wrapped[:, k] = np.where(u >= period, u - period, u)
        return wrapped

    def _moved_too_far(self, position):
        moved = position - self.reference
        return (moved * moved).max() > self.axis_limit2

    def _build(self, position):
        from scipy.spatial import cKDTree  # imported on use: the compiled backend never needs it

        size = self.group_size or len(position)
        periodic = any(self.periods)
        searched = self._wrapped(position) if periodic else position
        boxsize = self.periods if periodic else None
        pairs = np.concatenate([start + cKDTree(searched[start:start + size], boxsize=boxsize).query_pairs(
            self.reach + self.skin, output_type="ndarray").reshape(-1, 2) for start in range(0, len(position), size)])
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]  # a fixed order: reproducible sums
        if self.radius is not None or periodic:
            d = self.displacement(position, pairs[:, 0], pairs[:, 1])
            radius = self.radius if self.radius is not None else np.full(len(position), 0.5 * self.reach)
            reach = radius[pairs[:, 0]] + radius[pairs[:, 1]] + self.skin
            pairs = pairs[np.einsum("ij,ij->i", d, d) < reach * reach]  # the compiled search's test
        self.first, self.second = pairs[:, 0].copy(), pairs[:, 1].copy()
        self.reference = position.copy()
        self.builds += 1
