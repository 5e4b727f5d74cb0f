"""Time integrators (components): velocity Verlet and Gear predictor–corrector."""
from granflow.integrate.base import Integrator
from granflow.integrate.gear import Gear
from granflow.integrate.verlet import VelocityVerlet

BUILTIN_INTEGRATORS = (VelocityVerlet, Gear)


def make_integrator(name, **parameters):
    """A fresh integrator instance from a registered component name."""
    from granflow.registry import get_registry

    return get_registry().get("integrator", name)(**parameters)


__all__ = ["Integrator", "VelocityVerlet", "Gear", "make_integrator", "BUILTIN_INTEGRATORS"]
