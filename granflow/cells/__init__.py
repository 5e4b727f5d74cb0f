"""Cells (components): the walls, periodic boundaries, base and lid that hold a bed."""
from granflow.cells.base import SURFACE_PAIR_TYPES, Cell, Lid, Wall
from granflow.cells.box import Box
from granflow.cells.cylinder import Cylinder
from granflow.cells.primitives import Plane, VerticalCylinder, WallPrimitive

BUILTIN_CELLS = (Cylinder, Box)

__all__ = ["Cell", "Wall", "Lid", "WallPrimitive", "Plane", "VerticalCylinder", "Cylinder", "Box", "BUILTIN_CELLS",
           "SURFACE_PAIR_TYPES"]
