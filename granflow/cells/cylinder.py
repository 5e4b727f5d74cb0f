"""The cylinder cell (the paper's, and the default): a vertical cylinder about the z axis with a
flat moving base, an open top unless it has a lid."""
import math

import attrs
import numpy as np

from granflow.cells.base import Cell, Wall, lid_field
from granflow.cells.primitives import Plane, VerticalCylinder
from granflow.config.fields import boolean, number
from granflow.errors import ConfigError

BASE = Wall("the base", "grain_base", Plane, (0.0, 0.0, 1.0, 0.0), moves_with_base=True)
"""The flat base z = z_b(t) (shared by the built-in cells)."""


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
        return tuple(walls + ([self.lid.wall(stroke, Plane)] if self.lid is not None else []))

    @property
    def base_area(self):
        """π R², m²."""
        return math.pi * self.radius**2

    def lateral(self, radius_max):
        """(π (R − r_max)², draw): a grain of radius r is drawn uniformly within R − r of the axis."""

        def draw(r, rng):
            rho, angle = (self.radius - r) * np.sqrt(rng.random()), 2.0 * np.pi * rng.random()
            return rho * np.cos(angle), rho * np.sin(angle)

        return math.pi * (self.radius - radius_max) ** 2, draw

    def column_height(self, volume, radius_max, packing):
        """V / ((R − r_max)² packing): π times the height of a column of solid fraction
        ``packing`` (kept so that every existing run inserts the same bed)."""
        return volume / ((self.radius - radius_max) ** 2 * packing)

    def check(self, largest_radius, cutoff, grain_key):
        if self.side_wall and largest_radius > self.radius:
            raise ConfigError(grain_key, f"a grain of radius {largest_radius:g} m does not fit in the cell "
                                         f"(radius {self.radius:g} m)")

    def to_dict(self):
        data = super().to_dict()
        del data["type"]  # the default cell: its dict is as before cells were components
        return data
