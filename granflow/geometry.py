"""The cell (cylindrical side wall, flat base, open top), grain insertion and pair search."""
import attrs
import numpy as np
from scipy.spatial import cKDTree

from granflow.errors import ConfigError

_INSERTION_ATTEMPTS = 2000


def insert_grains(count, radius, cell_radius, floor, packing, rng):
    """Random non-overlapping centres (m), shape (count, 3), in a column above ``floor`` (m).

    The column has radius ``cell_radius − radius`` and the height at which ``count`` grains fill
    a solid fraction ``packing``. Grains are placed one at a time by rejection sampling from
    ``rng`` (a numpy Generator), so the same seed gives the same bed.
    """
    inner = cell_radius - radius
    height = count * (4.0 / 3.0) * radius**3 / (inner**2 * packing)
    placed = np.empty((count, 3))
    for n in range(count):
        for _ in range(_INSERTION_ATTEMPTS):
            rho, angle = inner * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            candidate = np.array([rho * np.cos(angle), rho * np.sin(angle), floor + radius + height * rng.random()])
            gaps = np.sum((placed[:n] - candidate) ** 2, axis=1)
            if n == 0 or gaps.min() >= (2.0 * radius) ** 2:
                placed[n] = candidate
                break
        else:
            raise ConfigError("grains.packing", f"could not insert grain {n + 1} of {count} without overlap; "
                                                f"lower grains.packing (now {packing})")
    return placed


@attrs.define(eq=False)
class NeighbourList:
    """Verlet list: all grain pairs closer than 2 r_max + skin, rebuilt when any grain has
    moved more than skin/2 since the last build (then no contact can be missed)."""

    reach: float
    skin: float
    first: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    second: np.ndarray = attrs.field(factory=lambda: np.empty(0, dtype=np.intp))
    reference: np.ndarray = None
    builds: int = 0

    def pairs(self, position):
        """(first, second) index arrays of candidate pairs for these positions."""
        if self.reference is None or self._moved_too_far(position):
            self._build(position)
        return self.first, self.second

    def _moved_too_far(self, position):
        moved = position - self.reference
        return np.einsum("ij,ij->i", moved, moved).max() > (0.5 * self.skin) ** 2

    def _build(self, position):
        pairs = cKDTree(position).query_pairs(self.reach + self.skin, output_type="ndarray")
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]  # a fixed order: reproducible sums
        self.first, self.second = pairs[:, 0].copy(), pairs[:, 1].copy()
        self.reference = position.copy()
        self.builds += 1
