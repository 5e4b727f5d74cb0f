"""The cell (cylindrical side wall, flat base, open top), grain insertion and pair search."""
import math

import attrs
import numpy as np

from granflow.errors import ConfigError

_INSERTION_ATTEMPTS = 2000


def initial_bed(config, floor, seed):
    """The bed a run with ``seed`` starts from above ``floor`` (m): positions (m) and velocities
    (m/s), (N, 3) each, then radii (m), masses (kg) and species indices, (N,) each. Radii are
    drawn first (``config.grains.draw``), then the grains inserted, then their velocities drawn
    (Gaussian components of RMS speed ``initial_speed`` per species), all from one generator."""
    grains, cell, rng = config.grains, config.cell, np.random.default_rng(seed)
    radius, mass, species = grains.draw(rng)
    if cell.side_wall and radius.max() > cell.radius:
        raise ConfigError(grains.key(int(species[np.argmax(radius)]), "radius"),
                          f"a grain of radius {radius.max():g} m does not fit in the cell (radius {cell.radius} m)")
    position = insert_grains(radius, cell.radius, floor, grains.packing, rng)
    scale = grains.per_grain("initial_speed")[:, None] / math.sqrt(3.0)
    return position, rng.normal(scale=scale, size=(grains.count, 3)), radius, mass, species


def insert_grains(radius, cell_radius, floor, packing, rng):
    """Random non-overlapping centres (m), shape (N, 3), for grains of radii ``radius`` (m, (N,))
    in a column above ``floor`` (m).

    The column has the height at which the grains fill a solid fraction ``packing`` of a cylinder
    of radius ``cell_radius − r_max``; a grain of radius r is placed within ``cell_radius − r``
    of the axis. Grains are placed one at a time, largest first, by rejection sampling from
    ``rng`` (a numpy Generator), so the same seed gives the same bed. Placed grains are binned
    in cubes of side 2 r_max, so a candidate is tested against its 27 neighbouring cubes only
    (O(N) insertion for a bounded size ratio).
    """
    count, largest = len(radius), float(radius.max())
    sizes, counts = np.unique(radius, return_counts=True)
    volume = sum(int(n) * (4.0 / 3.0) * float(r) ** 3 for r, n in zip(sizes, counts))
    height = volume / ((cell_radius - largest) ** 2 * packing)
    side = 2.0 * largest
    placed = np.empty((count, 3))
    bins = {}
    for placed_so_far, n in enumerate(np.argsort(-radius, kind="stable")):
        r = float(radius[n])
        for _ in range(_INSERTION_ATTEMPTS):
            rho, angle = (cell_radius - r) * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            candidate = (rho * np.cos(angle), rho * np.sin(angle), floor + r + height * rng.random())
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

    def pairs(self, position):
        """(first, second) index arrays of candidate pairs for these positions."""
        if self.reference is None or self._moved_too_far(position):
            self._build(position)
        return self.first, self.second

    @property
    def axis_limit2(self):
        """The squared displacement along one axis (m²) beyond which the list is rebuilt."""
        return (0.5 * self.skin) ** 2 / 3.0

    def _moved_too_far(self, position):
        moved = position - self.reference
        return (moved * moved).max() > self.axis_limit2

    def _build(self, position):
        from scipy.spatial import cKDTree  # imported on use: the compiled backend never needs it

        size = self.group_size or len(position)
        pairs = np.concatenate([start + cKDTree(position[start:start + size]).query_pairs(
            self.reach + self.skin, output_type="ndarray").reshape(-1, 2) for start in range(0, len(position), size)])
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]  # a fixed order: reproducible sums
        if self.radius is not None:
            d = position[pairs[:, 0]] - position[pairs[:, 1]]
            reach = self.radius[pairs[:, 0]] + self.radius[pairs[:, 1]] + self.skin
            pairs = pairs[np.einsum("ij,ij->i", d, d) < reach * reach]  # the compiled search's test
        self.first, self.second = pairs[:, 0].copy(), pairs[:, 1].copy()
        self.reference = position.copy()
        self.builds += 1
