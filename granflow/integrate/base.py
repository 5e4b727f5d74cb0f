"""The integrator component: advances positions and velocities given an acceleration callback.

Every integrator takes the same callback ``acceleration(x, v, t) -> a`` (arrays of one shape, SI
units) and works in place on the arrays ``x`` (m) and ``v`` (m/s) it was started with. It keeps
whatever history it needs (Gear's scaled derivatives) in its own arrays, exposed through
``history()``/``restore()`` so a checkpoint can hold the complete state.
"""
from typing import ClassVar


class Integrator:
    """Base class; subclasses are attrs classes whose fields are their YAML parameters."""

    name: ClassVar[str]
    design_order: ClassVar[int]
    """Global order of accuracy in dt the scheme is designed for (verified by the tests)."""

    def start(self, x, v, t, dt, acceleration):
        """Prepare to advance (x, v) from time t with step dt; evaluates the callback once."""
        raise NotImplementedError  # pragma: no cover

    def step(self, x, v, t, dt, acceleration):
        """Advance x and v in place from t to t + dt; returns the acceleration at t + dt."""
        raise NotImplementedError  # pragma: no cover

    def history(self):
        """The integrator's own state as a dict of numpy arrays (for checkpoints)."""
        raise NotImplementedError  # pragma: no cover

    def restore(self, history):
        """Reload a state produced by ``history()``."""
        raise NotImplementedError  # pragma: no cover
