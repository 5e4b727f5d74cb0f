"""The box cell: a rectangular cell with plane side walls or periodic sides, or a fully periodic
box without base or gravity (a homogeneous granular gas)."""
import attrs

from granflow.cells.base import AXES, Cell, Wall, box_outline, extrusion, lid_field, polygon
from granflow.cells.cylinder import BASE
from granflow.cells.primitives import Plane
from granflow.config.fields import boolean, join, parse_number
from granflow.errors import ConfigError


def _sizes(value, path):
    if not isinstance(value, (list, tuple)) or len(value) not in (2, 3):
        raise ConfigError(path, f"must be a list [Lx, Ly] or [Lx, Ly, Lz] (m), got {value!r}")
    return tuple(parse_number(item, join(path, str(k)), minimum=0, exclusive_minimum=True)
                 for k, item in enumerate(value))


def _axes(value, path):
    if not isinstance(value, (list, tuple)):
        raise ConfigError(path, f"must be a list of axes among x, y, z, got {value!r}")
    for k, axis in enumerate(value):
        if axis not in AXES:
            raise ConfigError(join(path, str(k)), f"unknown axis {axis!r} (known: x, y, z)")
        if axis in value[:k]:
            raise ConfigError(join(path, str(k)), f"axis {axis!r} given twice")
    return tuple(sorted(value, key=AXES.index))


@attrs.frozen
class Box(Cell):
    """``cell: {type: box, size, periodic, base, lid}``: a box of ``size`` [Lx, Ly] (m) centred
    on the z axis (x in [−Lx/2, Lx/2], likewise y) above the base, with a plane wall on each side
    that is not ``periodic``. With ``periodic: [x, y, z]`` and ``size: [Lx, Ly, Lz]`` it is a
    fully periodic box (z in [0, Lz]) with no walls and no base: a granular gas."""

    name = "box"
    size: tuple = attrs.field(metadata={"parse": _sizes, "doc": "[Lx, Ly] (m), or [Lx, Ly, Lz] when z is periodic"})
    periodic: tuple = attrs.field(default=(), metadata={"parse": _axes, "doc": "the periodic axes (x, y, z)"})
    base: bool = boolean(True, doc="whether the base exists (a box periodic in z has none)")
    lid: object = lid_field()

    def __attrs_post_init__(self):
        periodic_z = "z" in self.periodic
        if periodic_z != (len(self.size) == 3):
            raise ConfigError("size", "give [Lx, Ly, Lz] exactly when z is periodic (else [Lx, Ly])")
        if periodic_z and self.base:
            raise ConfigError("base", "a box periodic in z has no base: set base: false")
        if periodic_z and self.lid is not None:
            raise ConfigError("lid", "a box periodic in z has no lid")

    def walls(self, stroke):
        walls = []
        for k, axis in enumerate(("x", "y")):
            if axis not in self.periodic:
                half = 0.5 * self.size[k]
                normal = tuple(1.0 if m == k else 0.0 for m in range(3))
                walls.append(Wall(f"the wall at {axis} = -{half:g} m", "grain_wall", Plane, (*normal, -half)))
                walls.append(Wall(f"the wall at {axis} = {half:g} m", "grain_wall", Plane,
                                  (*(-c if c else 0.0 for c in normal), -half)))
        walls += [BASE] if self.base else []
        return tuple(walls + ([self.lid.wall(stroke)] if self.lid is not None else []))

    def surfaces(self, stroke, height):
        """The side walls (rectangles from z = 0 to ``height``, or under a lid to its highest
        position), the base (the rectangle Lx × Ly at z = 0, moving with the base), the lid, and
        in a periodic box the outline of the periodic box (a wireframe, z from 0 to that top or Lz)."""
        (lx, ly), top = (0.5 * side for side in self.size[:2]), self._top(stroke, height)
        names = iter(wall.name for wall in self.walls(stroke) if wall.pair == "grain_wall")  # in this order
        surfaces = []
        for k, axis in enumerate(("x", "y")):
            if axis not in self.periodic:
                half, other = 0.5 * self.size[k], 0.5 * self.size[1 - k]
                for side, where in ((-half, "low"), (half, "high")):
                    ends = [(side, -other), (side, other)] if k == 0 else [(-other, side), (other, side)]
                    surfaces.append(extrusion(next(names), f"wall_{axis}_{where}", ends, 0.0, top, closed=False))
        rectangle = [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]
        surfaces += [polygon("the base", "base", rectangle, 0.0, moves_with_base=True)] if self.base else []
        surfaces += [self.lid.surface(stroke, rectangle)] if self.lid is not None else []
        if self.periodic:
            surfaces.append(box_outline("the periodic box", "periodic_box", (-lx, -ly, 0.0), (lx, ly, top)))
        return tuple(surfaces)

    def _top(self, stroke, height):
        """The top (m) of the walls drawn: Lz, the lid's highest position, or ``height``."""
        if "z" in self.periodic:
            return self.size[2]
        return self.lid.highest(stroke) if self.lid is not None else height

    @property
    def periods(self):
        return tuple(self.size[k] if axis in self.periodic else 0.0 for k, axis in enumerate(AXES))

    @property
    def origin(self):
        return (-0.5 * self.size[0], -0.5 * self.size[1], 0.0)

    @property
    def base_area(self):
        """Lx Ly, m² (0 without a base: a gas has no heat flux from a base)."""
        return self.size[0] * self.size[1] if self.base else 0.0

    def lateral(self, radius_max):
        """(area, draw): (Lx − 2 r_max)(Ly − 2 r_max), and a centre drawn uniformly at least r from
        every side (periodic ones too: no grain is inserted across a face)."""

        def draw(r, rng):
            return tuple(-0.5 * side + r + (side - 2.0 * r) * rng.random() for side in self.size[:2])

        return (self.size[0] - 2.0 * radius_max) * (self.size[1] - 2.0 * radius_max), draw

    def insertion_height(self, floor, stroke):
        """A fully periodic box is filled whole (z in [0, Lz]); otherwise as every cell."""
        if "z" in self.periodic:
            return self.size[2], True
        return super().insertion_height(floor, stroke)

    def check(self, largest_radius, cutoff, grain_key):
        for k, side in enumerate(self.size):
            axis = AXES[k]
            if side <= 2.0 * largest_radius:
                raise ConfigError(join("cell.size", str(k)), f"{side:g} m is not wider than a grain "
                                                              f"(diameter {2.0 * largest_radius:g} m)")
            if axis in self.periodic and side < 2.0 * cutoff:
                raise ConfigError(join("cell.size", str(k)), f"the periodic side {side:g} m is shorter than twice the "
                                                              f"pair cutoff ({2.0 * cutoff:.4g} m: 2 r_max + skin)")
