"""What a viewer shows besides the grains, rebuilt from a run's layout: the cell and the base.

The run's resolved config (the layout's ``config`` attribute, YAML) gives the cell — the
component of ``cell`` (``granflow.cells``; a cylinder when its ``type`` is absent), whose
``surfaces(stroke, height)`` are what the viewers draw and ``bounds`` OVITO's simulation cell —
and the driver, whose ``phase(t)`` is the base phase and ``stroke`` the top of the base's
travel (a fixed lid is that high plus its height); the ``time_step`` attribute (s) numbers the
steps. A cell or driver that cannot be rebuilt (a plugin that is not installed, a config that no
longer parses) is left out: the viewers then show the grains alone, without a phase, and
surfaces placed by the stroke as if it were 0.
"""
import math

import attrs
import numpy as np
import yaml

from granflow.errors import InputError

WALL_HEIGHT_FACTOR = 2.0
"""The walls of an open cell drawn rise to this many times the top of the highest grain of the
first frame written (the top is open, so the height is only for display)."""


@attrs.frozen
class Scene:
    """The cell and base of a run: ``cell`` (a ``granflow.cells.Cell``, or None where it cannot
    be rebuilt), ``time_step`` (s; NaN if unknown), ``driver`` (the base's driver, or None where
    it cannot be rebuilt, e.g. a plugin driver that is not installed) and ``run_id`` (or None)."""

    cell: object
    time_step: float
    driver: object
    run_id: object

    @property
    def stroke(self):
        """The highest base position (m): the driver's stroke (0 without a driver)."""
        return float(self.driver.stroke) if self.driver is not None else 0.0

    @property
    def periods(self):
        """The cell's period (m) along x, y, z (0: not periodic)."""
        return tuple(self.cell.periods) if self.cell is not None else (0.0, 0.0, 0.0)

    def surfaces(self, height):
        """The cell's surfaces (``granflow.cells.base.Surface``), open walls drawn up to ``height`` (m)."""
        return tuple(self.cell.surfaces(self.stroke, height)) if self.cell is not None else ()

    def bounds(self, height):
        """(low corner, high corner) (m) of the box shown as the cell, or None (no cell, or a
        cell without surfaces or periods)."""
        return self.cell.bounds(self.stroke, height) if self.cell is not None else None

    def step(self, t):
        """The step number at time ``t`` (s), or None without a time step."""
        return round(t / self.time_step) if math.isfinite(self.time_step) and self.time_step > 0 else None

    def phase(self, t):
        """The base phase (rad, in [0, 2π)) at time ``t`` (s), or None for a base without a period."""
        if self.driver is None or not math.isfinite(self.driver.period):
            return None
        return float(self.driver.phase(t))

    def wall_height(self, position, radius):
        """Height (m) of the open walls drawn, from the first frame's ``position`` (m, (N, 3)) and
        the grains' ``radius`` (m): ``WALL_HEIGHT_FACTOR`` times its highest grain top, or times
        the cell's half width if that is higher (the radius of a cylinder)."""
        return WALL_HEIGHT_FACTOR * float(np.max(position[:, 2] + radius, initial=self._half_width()))

    def _half_width(self):
        """Half the narrower horizontal side (m) of the cell's box (0 without one)."""
        bounds = self.bounds(0.0)
        if bounds is None:
            return 0.0
        low, high = bounds
        return 0.5 * min(high[0] - low[0], high[1] - low[1])


def scene_of(layout):
    """The Scene of a writer's ``layout`` (``granflow.io.layout.output_layout``)."""
    attributes = layout["attributes"]
    config = yaml.safe_load(attributes.get("config", "")) or {}
    if not isinstance(config, dict):
        config = {}
    return Scene(_cell(config.get("cell")), float(attributes.get("time_step", math.nan)),
                 _component("driver", config.get("driver")), attributes.get("run_id"))


def _cell(data):
    """The cell component of a run config's ``cell`` section (a cylinder when its ``type`` is
    absent), or None if it cannot be built."""
    if isinstance(data, dict) and "type" not in data:
        data = {"type": "cylinder", **data}
    return _component("cell", data)


def _component(kind, data):
    """The ``kind`` component of ``data``, or None where it cannot be built (e.g. a plugin that
    is not installed)."""
    from granflow.config.fields import build_component

    try:
        return build_component(kind, data, kind)
    except InputError:
        return None
