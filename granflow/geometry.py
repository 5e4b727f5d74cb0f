"""The cell (cylindrical side wall, flat base, open top), grain insertion and pair search."""
import attrs
import numpy as np

from granflow.errors import ConfigError

_INSERTION_ATTEMPTS = 2000


def insert_grains(count, radius, cell_radius, floor, packing, rng):
    """Random non-overlapping centres (m), shape (count, 3), in a column above ``floor`` (m).

    The column has radius ``cell_radius − radius`` and the height at which ``count`` grains fill
    a solid fraction ``packing``. Grains are placed one at a time by rejection sampling from
    ``rng`` (a numpy Generator), so the same seed gives the same bed. Placed grains are binned
    in cubes of side 2r, so a candidate is tested against its 27 neighbouring cubes only
    (O(N) insertion).
    """
    inner = cell_radius - radius
    height = count * (4.0 / 3.0) * radius**3 / (inner**2 * packing)
    contact2 = (2.0 * radius) ** 2
    placed = np.empty((count, 3))
    bins = {}
    for n in range(count):
        for _ in range(_INSERTION_ATTEMPTS):
            rho, angle = inner * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            candidate = (rho * np.cos(angle), rho * np.sin(angle), floor + radius + height * rng.random())
            key = tuple(int(np.floor(c / (2.0 * radius))) for c in candidate)
            if all(_clear(placed, bins.get((key[0] + a, key[1] + b, key[2] + c), ()), candidate, contact2)
                   for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)):
                placed[n] = candidate
                bins.setdefault(key, []).append(n)
                break
        else:
            raise ConfigError("grains.packing", f"could not insert grain {n + 1} of {count} without overlap; "
                                                f"lower grains.packing (now {packing})")
    return placed


def _clear(placed, neighbours, candidate, contact2):
    """Whether ``candidate`` is at least 2r (``contact2`` = (2r)²) from every grain in ``neighbours``."""
    return all((placed[k, 0] - candidate[0]) ** 2 + (placed[k, 1] - candidate[1]) ** 2
               + (placed[k, 2] - candidate[2]) ** 2 >= contact2 for k in neighbours)


@attrs.define(eq=False)
class NeighbourList:
    """Verlet list: all grain pairs closer than 2 r_max + skin, rebuilt when a grain has moved
    along some axis by more than (skin/2)/√3 since the last build. Then no grain has moved
    more than skin/2 in all (so no contact can be missed); the per-axis test is what the
    compiled kernel evaluates in its vectorised integration loop, and both backends use it."""

    reach: float
    skin: float
    group_size: int = None
    """Grains per replica: pairs only form within consecutive blocks of this many (None: one block)."""
    first: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    second: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    reference: np.ndarray = None
    builds: int = 0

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
        self.first, self.second = pairs[:, 0].copy(), pairs[:, 1].copy()
        self.reference = position.copy()
        self.builds += 1
