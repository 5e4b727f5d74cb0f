"""The cell component: the walls, periodic boundaries, base and lid that hold a bed.

A cell is a frozen attrs class whose fields are its YAML keys (``cell: {type: <name>, ...}``;
``cylinder`` when ``type`` is absent). It describes its geometry to both step kernels as data,
never as code of its own in a loop:

``walls(stroke)``
    its walls, a tuple of ``Wall`` (each a wall primitive of ``granflow.cells.primitives`` with
    its parameters, its pair type — grain_wall, grain_base or grain_lid — and whether it moves
    with the base), for a driver whose base rises to ``stroke`` (m). Each wall keeps its own
    contact history per grain, so a grain in a box corner has one per wall it touches. The base
    is the one wall of pair type grain_base (at most one); its episodes are logged and its work
    is the heat flux's.
``periods``
    the period (m) along x, y, z, 0 for an axis that is not periodic; ``origin`` the low corner
    (m) of the periodic box along its periodic axes.
``base_area``
    the area (m²) the base's power is divided by (the heat flux).
``lateral(radius_max)``
    the horizontal region the centres of inserted grains lie in: its area (m²) for grains of
    radius up to ``radius_max`` and a sampler ``draw(r, rng) -> (x, y)`` of a centre for a grain
    of radius r; ``column_height(radius, packing)`` the height (m) of the column an open cell's
    grains of radii ``radius`` (m, array) are inserted into (by default that at which they fill a
    solid fraction ``packing`` of it).
``insertion_height(floor, stroke)``
    the top (m) below which grains inserted on a base at height ``floor`` (m) must lie (``inf``:
    no limit), for a base rising to ``stroke`` (m), and whether the grains
    fill the whole height from the floor (under a lid; a cell without a floor: a gas) rather
    than a column of ``grains.packing``.
``check(largest_radius, cutoff, grain_key)``
    a ConfigError naming the key (the cell's, or ``grain_key``, the largest grains' radius key)
    if grains of ``largest_radius`` (m) do not fit or a periodic side is shorter than twice the
    pair cutoff ``cutoff`` (m).
``surfaces(stroke, height)``
    its surfaces as a viewer shows them (``granflow export``, ``granflow animate``): a tuple of
    ``Surface`` (a name, a polygon mesh or wireframe, and whether it moves with the base) for a
    base rising to ``stroke`` (m), the walls of an open top drawn up to ``height`` (m, a display
    height: the exporters take twice the top of the bed). Optional: by default a cell has none
    (a viewer then shows the grains alone).
``bounds(stroke, height)``
    the box a viewer shows as the cell (OVITO's simulation cell): (low corner, high corner) (m),
    the periodic box along the periodic axes; by default the box around the surfaces (those
    that move with the base over its stroke), up to ``height`` at least in an open cell, or
    None without surfaces.

Rules the kernels rely on: the base (at most one wall of pair type grain_base) moves with the
base, since its work is Σ F u_b dt; a wall of pair type grain_wall is fixed (only the base and a
lid may move with the base: the work of a moving lid is the one other work the balance counts); a
primitive's ``near`` returns a bool (the kernel combines the walls' tests with ``|``); its
``parameter_names`` are labels, only their count and order matter; a wall's name is one line of
text (messages use it; the kernel's source does not, so sizes in a name do not cost a compile).

Cells register through the ``granflow_cells`` hook; ``granflow.testing.check_cell`` checks a
cell against this contract.
"""
import math
from typing import ClassVar

import attrs
import numpy as np

from granflow.cells.primitives import Plane
from granflow.config.fields import boolean, number
from granflow.errors import ConfigError

SURFACE_PAIR_TYPES = ("grain_wall", "grain_base", "grain_lid")
"""The pair types of a grain and a wall of the cell."""
AXES = ("x", "y", "z")


@attrs.frozen
class Wall:
    """One wall of a cell: its ``name`` (for messages: "the side wall", "the base"), its
    ``pair`` type, its ``primitive`` class with ``parameters`` (floats, in the primitive's
    ``parameter_names`` order), and whether it ``moves_with_base`` (displaced by z_b, moving at
    u_b) or is fixed."""

    name: str
    pair: str
    primitive: type
    parameters: tuple
    moves_with_base: bool = False


@attrs.frozen
class Lid:
    """``cell.lid``: a horizontal plane closing the cell from above, ``height`` (m) above the base
    when it ``moves_with_base``, else above the top of the base's stroke (fixed)."""

    height: float = number(doc="height above the base (moving) or above the top of its stroke (fixed), m",
                           minimum=0, exclusive_minimum=True)
    moves_with_base: bool = boolean(False, doc="whether the lid moves with the base (else it is fixed)")

    def wall(self, stroke):
        """The lid as a ``Wall`` (a downward plane at ``lowest(stroke)``, shifted by z_b when it
        moves with the base) for a base rising to ``stroke`` (m)."""
        return Wall("the lid", "grain_lid", Plane, (0.0, 0.0, -1.0, -self.lowest(stroke)), self.moves_with_base)

    def surface(self, stroke, outline):
        """The lid as a ``Surface``: the horizontal polygon ``outline`` (m, (V, 2) x, y) at the
        lid's height (that when z_b = 0, if it moves with the base)."""
        return polygon("the lid", "lid", outline, self.lowest(stroke), self.moves_with_base)

    def highest(self, stroke):
        """The highest height (m) the lid reaches."""
        return stroke + self.height

    def lowest(self, stroke):
        """The lowest height (m) the lid reaches (the base's lowest position is 0)."""
        return self.height if self.moves_with_base else stroke + self.height

    def above(self, base, stroke):
        """The lid's height (m) when the base is at height ``base`` (m)."""
        return base + self.height if self.moves_with_base else stroke + self.height


@attrs.frozen(eq=False)
class Surface:
    """One surface of a cell as a viewer shows it: its ``name`` (as its wall's: "the side wall",
    "the base", "the lid"), a ``key`` naming its files (letters, digits and ``_``: "side_wall",
    "base"), ``vertices`` (m, a float array (V, 3)) and ``faces`` (a tuple of tuples of vertex
    indices: polygons, or polylines when ``lines``: a wireframe such as the outline of a
    periodic box), and whether it ``moves_with_base``: its vertices are then where they are when
    z_b = 0, and a viewer raises them by z_b(t)."""

    name: str
    key: str
    vertices: np.ndarray = attrs.field(converter=lambda v: np.asarray(v, dtype=float).reshape(-1, 3))
    faces: tuple = attrs.field(converter=lambda faces: tuple(tuple(int(i) for i in face) for face in faces))
    moves_with_base: bool = False
    lines: bool = False

    def shifted(self, base_position):
        """The vertices (m) with the base at ``base_position`` (m): raised by it if the surface
        moves with the base."""
        if not self.moves_with_base:
            return self.vertices
        return self.vertices + np.array([0.0, 0.0, float(base_position)])


def polygon(name, key, outline, z, moves_with_base=False):
    """A flat horizontal ``Surface``: the polygon of ``outline`` (m, (V, 2) x, y in order) at height ``z`` (m)."""
    outline = np.asarray(outline, dtype=float)
    vertices = np.column_stack([outline, np.full(len(outline), float(z))])
    return Surface(name, key, vertices, (tuple(range(len(outline))),), moves_with_base)


def extrusion(name, key, outline, bottom, top, closed=True):
    """A vertical ``Surface``: the polyline ``outline`` (m, (V, 2) x, y) swept from z = ``bottom``
    to ``top`` (m), a quadrilateral per segment (the last back to the first if ``closed``)."""
    outline = np.asarray(outline, dtype=float)
    n = len(outline)
    vertices = np.vstack([np.column_stack([outline, np.full(n, float(bottom))]),
                          np.column_stack([outline, np.full(n, float(top))])])
    segments = n if closed else n - 1
    faces = [(k, (k + 1) % n, n + (k + 1) % n, n + k) for k in range(segments)]
    return Surface(name, key, vertices, faces)


def box_outline(name, key, low, high):
    """The 12 edges of the box from corner ``low`` to ``high`` (m) as a wireframe ``Surface``."""
    corners = [(x, y, z) for z in (low[2], high[2]) for y in (low[1], high[1]) for x in (low[0], high[0])]
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return Surface(name, key, corners, edges, lines=True)


class Cell:
    """Base class of cells (see the module docstring for the contract)."""

    name: ClassVar[str]
    lid: Lid = None

    def walls(self, stroke):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def periods(self):
        return (0.0, 0.0, 0.0)

    @property
    def origin(self):
        return (0.0, 0.0, 0.0)

    @property
    def base_area(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def lateral(self, radius_max):  # pragma: no cover - abstract
        raise NotImplementedError

    def column_height(self, radius, packing):
        area, _ = self.lateral(float(np.max(radius)))
        return grain_volume(radius) / (area * packing)

    def check(self, largest_radius, cutoff, grain_key):
        """No check beyond the fields' own."""

    def surfaces(self, stroke, height):
        """None to show (a cell that does not say: the grains alone)."""
        return ()

    def bounds(self, stroke, height):
        """The box around the surfaces (``stroke``: those moving with the base over it), up to
        ``height`` (m) at least in an open cell, the periodic box along periodic axes; None
        without surfaces and periods."""
        surfaces = self.surfaces(stroke, height)
        points = [surface.shifted(z) for surface in surfaces for z in (0.0, stroke)]
        if not points and not all(self.periods):
            return None
        points = np.vstack(points) if points else np.zeros((1, 3))
        low, high = points.min(axis=0), points.max(axis=0)
        if self.lid is None and not self.periods[2]:
            high[2] = max(high[2], height)
        for k, period in enumerate(self.periods):
            if period:
                low[k], high[k] = self.origin[k], self.origin[k] + period
        return tuple(map(float, low)), tuple(map(float, high))

    @property
    def periodic(self):
        """Whether some axis is periodic."""
        return any(self.periods)

    def wrap(self, position):
        """(wrapped, image): ``position`` (m, (N, 3); the kernels keep positions unwrapped) shifted
        by whole periods into the periodic box along its periodic axes, and the image counts (how
        many periods were taken off; int, (N, 3)); (position, None) in a cell without periods."""
        if not self.periodic:
            return position, None
        period = np.array([p if p > 0.0 else np.inf for p in self.periods])
        image = np.where(np.isfinite(period), np.floor((position - np.array(self.origin)) / period), 0.0)
        return position - image * np.where(np.isfinite(period), period, 0.0), image.astype(np.int32)

    def pair_types(self, stroke=0.0):
        """The surface pair types of this cell's walls (grain_grain is always present)."""
        return tuple(pair for pair in SURFACE_PAIR_TYPES if any(wall.pair == pair for wall in self.walls(stroke)))

    def insertion_height(self, floor, stroke):
        """(top, fill): grains inserted on a base at height ``floor`` (m) lie below ``top`` (m),
        and fill the whole height from the floor when ``fill``: under a lid, the space below it
        (a lid moving with the base is ``height`` above the floor); in an open cell, a column of
        ``grains.packing`` on the floor (top unbounded, fill False)."""
        return (self.lid.above(floor, stroke), True) if self.lid is not None else (math.inf, False)

    def to_dict(self):
        from granflow.config.fields import component_dict

        data = component_dict(self)
        if data.get("lid") is None:
            data.pop("lid", None)  # an open cell's dict is as before lids existed
        return data


def lid_field():
    """The optional ``lid`` section of a cell."""
    from granflow.config.fields import structure

    def parse(value, path):
        return None if value is None else structure(Lid, value, path)

    return attrs.field(default=None, metadata={"parse": parse, "doc": "a lid closing the cell (none: open top)"})


def grain_volume(radius):
    """(4/3) π Σ r³ (m³) of grains of radii ``radius`` (m, array)."""
    return 4.0 / 3.0 * math.pi * float(np.sum(np.asarray(radius, dtype=float) ** 3))


MAX_LID_FILL = 0.3
"""The largest share of the space under a lid (the region the grains' centres may take) that the
grains' volume may fill: random sequential insertion jams near 0.38."""


def check_lid_fits(cell, volume, radius_max, floor, stroke):
    """A ConfigError at ``cell.lid.height`` if grains of total ``volume`` (m³), radius up to
    ``radius_max`` (m), fill more than ``MAX_LID_FILL`` of the space their centres may take between
    ``floor`` (m) and the lid (where it is when the base is at ``floor``)."""
    top, _ = cell.insertion_height(floor, stroke)
    area, _ = cell.lateral(radius_max)
    space = area * (top - floor - 2.0 * radius_max)
    fraction = volume / space if space > 0.0 else math.inf
    if fraction > MAX_LID_FILL:
        above = "the base" if cell.lid.moves_with_base else "the top of the stroke"
        needed = volume / (area * MAX_LID_FILL) + 2.0 * radius_max + floor - top + cell.lid.height
        raise ConfigError("cell.lid.height", f"{cell.lid.height:g} m is too low to hold the bed (it would fill "
                                             f"{fraction:.3g} of the space under the lid, more than {MAX_LID_FILL:g}); "
                                             f"the lid must be at least {needed:.4g} m above {above}")
