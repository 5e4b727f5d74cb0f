"""Wall primitives: the surfaces a cell is built of, as elementwise contact functions.

A primitive is a class with a tuple ``parameter_names`` and two *static, elementwise* functions in
the numpy subset numba compiles (operators, ``np.sqrt``, ``np.floor``), so that one definition serves
the numpy reference (arrays of grains) and the compiled kernel (one grain), as contact laws do:

``near(x, y, z, radius, shift, *parameters)``
    whether a grain of ``radius`` (m) centred at (x, y, z) (m) may touch the wall: a cheap test
    that is true whenever ``contact`` would give an overlap > 0 (it may be true more often).
``contact(x, y, z, vx, vy, vz, radius, shift, speed, *parameters)``
    (overlap δ (m), the unit normal (n0, n1, n2) from the wall into the grain — the direction the
    wall pushes it — and the overlap rate dδ/dt (m/s), positive while they approach) of a grain
    moving at (vx, vy, vz) (m/s).

Walls translate only vertically: a wall that moves with the base is displaced by ``shift`` = z_b
(m) and moves at ``speed`` = u_b (m/s) along +z; a fixed wall has both 0. The grain's velocity
relative to the wall is then (vx, vy, vz − speed).
"""
from typing import ClassVar

import numpy as np


class WallPrimitive:
    """Base class of wall primitives (see the module docstring for the contract)."""

    name: ClassVar[str]
    parameter_names: ClassVar[tuple]

    @staticmethod
    def near(x, y, z, radius, shift, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError


class Plane(WallPrimitive):
    """The plane n · x = offset + shift n_z, with the unit normal n = (normal_x, normal_y,
    normal_z) pointing into the cell (the grains are on the side n · x > offset)."""

    name = "plane"
    parameter_names = ("normal_x", "normal_y", "normal_z", "offset")

    @staticmethod
    def near(x, y, z, radius, shift, normal_x, normal_y, normal_z, offset):
        return (offset + shift * normal_z) + radius - (x * normal_x + y * normal_y + z * normal_z) > 0.0

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, normal_x, normal_y, normal_z, offset):
        overlap = (offset + shift * normal_z) + radius - (x * normal_x + y * normal_y + z * normal_z)
        rate = -(vx * normal_x + vy * normal_y + vz * normal_z) + speed * normal_z
        return overlap, normal_x, normal_y, normal_z, rate


class VerticalCylinder(WallPrimitive):
    """The inside of the cylinder ρ = radius about the z axis (ρ² = x² + y²); the wall pushes a
    grain towards the axis."""

    name = "vertical_cylinder"
    parameter_names = ("radius",)

    @staticmethod
    def near(x, y, z, radius, shift, cell_radius):
        reach = cell_radius - radius  # beyond ρ = reach a grain may touch; a grain wider than the cell always may
        return (x * x + y * y > reach * reach) | (reach <= 0.0)

    @staticmethod
    def contact(x, y, z, vx, vy, vz, radius, shift, speed, cell_radius):
        rho = np.sqrt(x * x + y * y)
        o0, o1 = x / rho, y / rho
        return rho + radius - cell_radius, -o0, -o1, 0.0 * rho, vx * o0 + vy * o1


BUILTIN_PRIMITIVES = (Plane, VerticalCylinder)
