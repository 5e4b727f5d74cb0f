"""The cylinder cell (the paper's, and the default): a vertical cylinder about the z axis with a
flat moving base, an open top unless it has a lid."""
import math

import attrs
import numpy as np

from granflow.cells.base import Cell, Wall, extrusion, lid_field, polygon
from granflow.cells.primitives import Plane, VerticalCylinder
from granflow.config.fields import boolean, number
from granflow.errors import ConfigError

BASE = Wall("the base", "grain_base", Plane, (0.0, 0.0, 1.0, 0.0), moves_with_base=True)
"""The flat base z = z_b(t) (shared by the built-in cells)."""

SIDES = 96
"""Sides of the polygon that stands for the cylinder's circle in its surfaces."""


@attrs.frozen
class Cylinder(Cell):
    """``cell: {radius, side_wall, base, lid}``: a cylinder of ``radius`` (m); its side wall and
    base can be switched off (free grains)."""

    name = "cylinder"
    radius: float = number(doc="cylinder radius, m", minimum=0, exclusive_minimum=True)
    side_wall: bool = boolean(True, doc="whether the cylindrical side wall exists")
    base: bool = boolean(True, doc="whether the base exists (off: free grains)")
    lid: object = lid_field()

    def walls(self, stroke):
        walls = [Wall("the side wall", "grain_wall", VerticalCylinder, (self.radius,))] if self.side_wall else []
        walls += [BASE] if self.base else []
        return tuple(walls + ([self.lid.wall(stroke)] if self.lid is not None else []))

    def surfaces(self, stroke, height):
        """The side wall (a prism of ``SIDES`` sides on the circle of radius R, vertices on it,
        from z = 0 to ``height``, or under a lid to the lid's highest position), the base (that
        polygon at z = 0, moving with the base) and the lid (that polygon at its height), those
        the cell has."""
        angle = 2.0 * np.pi * np.arange(SIDES) / SIDES
        circle = self.radius * np.column_stack([np.cos(angle), np.sin(angle)])
        top = height if self.lid is None else self.lid.highest(stroke)
        surfaces = [extrusion("the side wall", "side_wall", circle, 0.0, top)] if self.side_wall else []
        surfaces += [polygon("the base", "base", circle, 0.0, moves_with_base=True)] if self.base else []
        return tuple(surfaces + ([self.lid.surface(stroke, circle)] if self.lid is not None else []))

    def bounds(self, stroke, height):
        """x, y in [−R, R] (walls or not), z from 0 to ``height``, or to the lid's highest position."""
        top = height if self.lid is None else self.lid.highest(stroke)
        return (-self.radius, -self.radius, 0.0), (self.radius, self.radius, top)

    @property
    def base_area(self):
        """π R², m² (0 without a base)."""
        return math.pi * self.radius**2 if self.base else 0.0

    def lateral(self, radius_max):
        """(π (R − r_max)², draw): a grain of radius r is drawn uniformly within R − r of the axis."""

        def draw(r, rng):
            rho, angle = (self.radius - r) * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            return rho * np.cos(angle), rho * np.sin(angle)

        return math.pi * (self.radius - radius_max) ** 2, draw

    def column_height(self, radius, packing):
        """(4/3) Σ r³ / ((R − r_max)² packing): the height at which the grains of radii ``radius``
        (m) fill a solid fraction ``packing`` of a cylinder of radius R − r_max (π cancels; the sum
        runs over the distinct radii in this order, so every existing run inserts the same bed)."""
        sizes, counts = np.unique(radius, return_counts=True)
        volume = sum(int(n) * (4.0 / 3.0) * float(r) ** 3 for r, n in zip(sizes, counts))
        return volume / ((self.radius - float(np.max(radius))) ** 2 * packing)

    def check(self, largest_radius, cutoff, grain_key):
        if self.side_wall and largest_radius > self.radius:
            raise ConfigError(grain_key, f"a grain of radius {largest_radius:g} m does not fit in the cell "
                                         f"(radius {self.radius:g} m)")

    def to_dict(self):
        data = super().to_dict()
        del data["type"]  # the default cell: its dict is as before cells were components
        return data
