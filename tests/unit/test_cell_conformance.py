"""granflow.testing.check_cell and check_wall_primitive: the built-in cells and wall primitives
conform; deliberately broken ones are caught by the check that names their flaw."""
import math
import types

import attrs
import numpy as np
import pytest

from granflow.cells import Box, Cell, Cylinder, Lid, Plane, VerticalCylinder, Wall
from granflow.cells.cylinder import BASE
from granflow.hookspecs import hookimpl
from granflow.registry import build_registry
from granflow.testing import (CELL_CHECKS, PRIMITIVE_CHECKS, ConformanceError, check_cell, check_wall_primitive)

RADIUS = 9.0e-3
"""The cylinder's radius, m (the paper's cell)."""
BUILTIN_CELLS = [Cylinder(RADIUS), Cylinder(RADIUS, lid=Lid(0.02)), Cylinder(RADIUS, lid=Lid(0.02, True)),
                 Cylinder(RADIUS, side_wall=False), Cylinder(RADIUS, side_wall=False, base=False),
                 Box((0.03, 0.025)), Box((0.03, 0.025), lid=Lid(0.01, True)), Box((0.03, 0.03), periodic=("x",)),
                 Box((0.03, 0.03), periodic=("x", "y")), Box((0.03, 0.03, 0.03), periodic=("x", "y", "z"), base=False)]
AROUND_THE_CYLINDER = ((-1.2 * RADIUS, -1.2 * RADIUS, -0.005), (1.2 * RADIUS, 1.2 * RADIUS, 0.005))


@pytest.mark.parametrize("cell", BUILTIN_CELLS, ids=repr)
def test_builtin_cells_conform(cell):
    check_cell(cell)


@pytest.mark.parametrize("cell", [Cylinder(2e-3), Box((0.004, 0.005), lid=Lid(2e-3))], ids=repr)
def test_builtin_cells_conform_for_small_grains(cell):
    check_cell(cell, radius=0.2e-3, velocity=2.0)


@pytest.mark.parametrize("cls, parameters, region", [
    (Plane, (0.0, 0.0, 1.0, 0.0), ((-0.01, -0.01, -0.005), (0.01, 0.01, 0.005))),
    (Plane, (0.6, 0.0, 0.8, -1e-3), ((-0.01, -0.01, -0.01), (0.01, 0.01, 0.01))),  # inclined: a hopper's wall
    (VerticalCylinder, (RADIUS,), AROUND_THE_CYLINDER),
], ids=["base", "inclined_plane", "vertical_cylinder"])
def test_builtin_primitives_conform(cls, parameters, region):
    check_wall_primitive(cls, parameters, region)


# Broken primitives, one flaw each (module level: the numba check imports them by name).

class NearMisses(VerticalCylinder):
    """Its near test forgets half the grain's radius: contacts of overlap < r/2 are missed."""

    name = "near_misses"

    @staticmethod
    def near(x, y, z, radius, shift, cell_radius):
        reach = cell_radius - 0.5 * radius
        return x * x + y * y > reach * reach


class NotUnit(VerticalCylinder):
    """Divides by the cell's radius instead of ρ: the normal's length is ρ/R."""

    name = "not_unit"

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius):
        rho = np.sqrt(x * x + y * y)
        return rho + radius - cell_radius, -x / cell_radius, -y / cell_radius, 0.0 * rho, (vx * x + vy * y) / rho


class Inward(VerticalCylinder):
    """Its normal points out of the cell (the wall would pull the grains through it)."""

    name = "inward"

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius):
        overlap, n0, n1, n2, rate = VerticalCylinder.contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius)
        return overlap, -n0, -n1, n2, rate


class WrongRateSign(VerticalCylinder):
    """Its overlap rate is positive while the grain leaves the wall."""

    name = "wrong_rate_sign"

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius):
        rho = np.sqrt(x * x + y * y)
        o0, o1 = x / rho, y / rho
        return rho + radius - cell_radius, -o0, -o1, 0.0 * rho, -(vx * o0 + vy * o1)


class IgnoresShift(Plane):
    """A plane that stays put although its rate says it moves with the base."""

    name = "ignores_shift"

    @staticmethod
    def near(x, y, z, radius, shift, normal_x, normal_y, normal_z, offset):
        return offset + radius - (x * normal_x + y * normal_y + z * normal_z) > 0.0

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, normal_x, normal_y, normal_z, offset):
        overlap = offset + radius - (x * normal_x + y * normal_y + z * normal_z)
        rate = -(vx * normal_x + vy * normal_y + vz * normal_z) + speed * normal_z
        return overlap, normal_x, normal_y, normal_z, rate


class Coupled(VerticalCylinder):
    """Its near test looks at the largest grain of the call: not elementwise."""

    name = "coupled"

    @staticmethod
    def near(x, y, z, radius, shift, cell_radius):
        reach = cell_radius - np.max(radius)
        return x * x + y * y > reach * reach


_REACH = {"share": 1.0}


class UsesDict(VerticalCylinder):
    """Reads a share from a module-level dict, which numba cannot type."""

    name = "uses_dict"

    @staticmethod
    def near(x, y, z, radius, shift, cell_radius):
        reach = cell_radius - _REACH["share"] * radius
        return (x * x + y * y > reach * reach) | (reach <= 0.0)


class FloatNear(VerticalCylinder):
    """Its near test gives 1.0 or 0.0, which the kernel cannot join with |."""

    name = "float_near"

    @staticmethod
    def near(x, y, z, radius, shift, cell_radius):
        return 0.5 + 0.5 * np.sign(x * x + y * y - (cell_radius - radius) ** 2)


class MissingParameter(VerticalCylinder):
    """Declares two parameters but its functions take one."""

    name = "missing_parameter"
    parameter_names = ("radius", "height")


class NoComma(VerticalCylinder):
    """``parameter_names = ("radius")`` is a string, not a tuple."""

    name = "no_comma"
    parameter_names = ("radius")


class UsesDictInContact(VerticalCylinder):
    """Its contact reads a module-level dict, which numba cannot type."""

    name = "uses_dict_in_contact"

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius):
        rho = np.sqrt(x * x + y * y)
        o0, o1 = x / rho, y / rho
        return rho + _REACH["share"] * radius - cell_radius, -o0, -o1, 0.0 * rho, vx * o0 + vy * o1


BROKEN_PRIMITIVES = [(NoComma, "primitive"), (MissingParameter, "elementwise"), (Coupled, "elementwise"),
                     (FloatNear, "elementwise"), (NearMisses, "near"), (NotUnit, "normal"), (Inward, "normal"),
                     (IgnoresShift, "shift"), (WrongRateSign, "rate"), (UsesDict, "numba"),
                     (UsesDictInContact, "numba")]


@pytest.mark.parametrize("cls, check", BROKEN_PRIMITIVES, ids=[cls.__name__ for cls, _ in BROKEN_PRIMITIVES])
def test_broken_primitive_fails_the_check_naming_its_flaw(cls, check):
    if check == "numba":
        pytest.importorskip("numba")
    if issubclass(cls, Plane):
        parameters, region = (0.0, 0.0, 1.0, 0.0), ((-0.01, -0.01, -0.005), (0.01, 0.01, 0.005))
    else:
        parameters, region = (RADIUS, 0.01) if cls is MissingParameter else (RADIUS,), AROUND_THE_CYLINDER
    with pytest.raises(ConformanceError, match=f"^{check}: ") as caught:
        check_wall_primitive(cls, parameters, region)
    assert caught.value.check == check and check in PRIMITIVE_CHECKS


def test_a_region_the_wall_does_not_cross_is_refused():
    with pytest.raises(ConformanceError, match="^contact: none of 4000 sampled grains touches the wall"):
        check_wall_primitive(VerticalCylinder, (RADIUS,), ((-1e-3, -1e-3, 0.0), (1e-3, 1e-3, 1e-3)))


# Broken cells, one flaw each.

@attrs.frozen
class WithPrimitive(Cylinder):
    """The cylinder with its side wall built of another primitive."""

    name = "with_primitive"
    primitive: type = VerticalCylinder

    def walls(self, stroke):
        return (Wall("the side wall", "grain_wall", self.primitive, (self.radius,)), BASE)


@attrs.frozen
class TwoBases(Cylinder):
    name = "two_bases"

    def walls(self, stroke):
        return (*super().walls(stroke), Wall("the second base", "grain_base", Plane, (0.0, 0.0, 1.0, -1e-3), True))


@attrs.frozen
class FixedBase(Cylinder):
    name = "fixed_base"

    def walls(self, stroke):
        return (Wall("the side wall", "grain_wall", VerticalCylinder, (self.radius,)),
                Wall("the base", "grain_base", Plane, (0.0, 0.0, 1.0, 0.0)))


@attrs.frozen
class ShortParameters(Cylinder):
    name = "short_parameters"

    def walls(self, stroke):
        return (Wall("the base", "grain_base", Plane, (0.0, 0.0, 1.0), True),)


@attrs.frozen
class NoBaseArea(Cylinder):
    name = "no_base_area"

    @property
    def base_area(self):
        return 0.0


@attrs.frozen
class LateralIgnoresRadius(Cylinder):
    """Draws centres up to the side wall: the grains drawn near it overlap it."""

    name = "lateral_ignores_radius"

    def lateral(self, radius_max):
        def draw(r, rng):
            rho, angle = self.radius * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            return rho * np.cos(angle), rho * np.sin(angle)

        return math.pi * self.radius**2, draw


@attrs.frozen
class PeriodicWithWalls(Box):
    """Periodic along x, yet keeps its walls across x."""

    name = "periodic_with_walls"

    def walls(self, stroke):
        return Box(self.size, base=self.base).walls(stroke)


@attrs.frozen
class WrongOrigin(Box):
    """Periodic along x and y, with the periodic box's corner at the centre of the cell."""

    name = "wrong_origin"

    @property
    def origin(self):
        return (0.0, 0.0, 0.0)


@attrs.frozen
class Named(Cylinder):
    """A cylinder under a name of its own: a plugin's cell."""

    name = "named"

    def to_dict(self):
        return Cell.to_dict(self)


@attrs.frozen
class Untyped(Cylinder):
    """Keeps the cylinder's dict, which leaves the type out (only the default cell may)."""

    name = "untyped"


@attrs.frozen
class LosesTheLid(Named):
    """Its dict leaves the lid out."""

    name = "loses_the_lid"

    def to_dict(self):
        data = super().to_dict()
        data.pop("lid")
        return data


@attrs.define
class Mutable(Cell):
    """Not frozen (its other members are left out: the fields check comes first)."""

    name = "mutable"
    radius: float = RADIUS


BROKEN_CELLS = [(Mutable(), "fields"), (TwoBases(RADIUS), "walls"), (FixedBase(RADIUS), "walls"),
                (ShortParameters(RADIUS), "walls"), (NoBaseArea(RADIUS), "base_area"),
                (Cylinder(RADIUS, lid=Lid(2e-3)), "insertion"), (LateralIgnoresRadius(RADIUS), "lateral"),
                (WithPrimitive(RADIUS, primitive=NearMisses), "near"),
                (WithPrimitive(RADIUS, primitive=NotUnit), "normal"),
                (WithPrimitive(RADIUS, primitive=WrongRateSign), "rate"),
                (PeriodicWithWalls((0.03, 0.03), periodic=("x",)), "periods"),
                (WrongOrigin((0.03, 0.03), periodic=("x", "y")), "periods"),
                (Named(RADIUS), "to_dict"), (Untyped(RADIUS), "to_dict")]  # not registered; no type


@pytest.mark.parametrize("cell, check", BROKEN_CELLS, ids=[f"{type(cell).__name__}-{check}" for cell, check in BROKEN_CELLS])
def test_broken_cell_fails_the_check_naming_its_flaw(cell, check):
    with pytest.raises(ConformanceError, match=f"^{check}: ") as caught:
        check_cell(cell)
    assert caught.value.check == check and check in CELL_CHECKS + PRIMITIVE_CHECKS


def test_a_wall_check_names_the_wall():
    with pytest.raises(ConformanceError, match=r"^rate: the side wall \(WrongRateSign\(0.009,\)\): for a grain"):
        check_cell(WithPrimitive(RADIUS, primitive=WrongRateSign))


def _registry(*classes):
    plugin = types.ModuleType("cells_under_test")
    plugin.granflow_cells = hookimpl(lambda: classes)
    return build_registry(extra_plugins=(plugin,))


def test_a_registered_cell_round_trips_through_its_dict():
    check_cell(Named(RADIUS, lid=Lid(0.02)), registry=_registry(Named))
    with pytest.raises(ConformanceError, match="^to_dict: .*must give type: 'untyped'"):
        check_cell(Untyped(RADIUS), registry=_registry(Untyped))


def test_a_dict_that_loses_a_field_is_caught():
    with pytest.raises(ConformanceError, match="^to_dict: build_component"):
        check_cell(LosesTheLid(RADIUS, lid=Lid(0.02)), registry=_registry(LosesTheLid))
