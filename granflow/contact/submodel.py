"""The tangential and rolling sub-models of a contact: the components a pair type adds to its law.

A sub-model describes a spring–dashpot–slider in the contact's tangent plane
(``granflow.contact.slider`` holds the mechanism both backends run): it supplies the spring
stiffness k (N/m) and the dashpot coefficient γ (N s/m) at each update, as *static,
elementwise* functions in the numpy subset numba compiles (as contact laws do), and its
friction coefficient μ caps the force at μ F_n, F_n being the normal force the pair type's law
returns (elastic plus damping, never negative: LAMMPS' ``limit_damping``)::

    spring(overlap, effective_radius, effective_mass, <parameters>)  -> k    (N/m)
    dashpot(overlap, effective_radius, effective_mass, <parameters>) -> γ    (N s/m)

with the overlap δ (m), the contact's effective radius R_eff (m: R_i R_j/(R_i + R_j) between
grains, the grain's radius against a wall or the base) and effective mass (kg). The parameter
names after these three are the class's attrs fields (its YAML keys) and must include
``friction``. ``keeps_history = False`` makes a slider without spring (the force −γ w, capped;
``spring`` is then not called); ``rescales_history = True`` scales the displacement down with
the stiffness when that falls (a shrinking Mindlin contact).

A tangential model (``TangentialModel``, registered through ``granflow_tangential_models``)
resists the slip of the contact points; a rolling model (``RollingModel``,
``granflow_rolling_models``) the rolling velocity R_eff (ω_i − ω_j) × n, with the torque
R_eff n × F_r.
"""
import inspect
from typing import ClassVar

import attrs

REQUIRED_PARAMETER = "friction"
LEADING_ARGUMENTS = ("overlap", "effective_radius", "effective_mass")


class SliderModel:
    """Base class of tangential and rolling sub-models (see the module docstring)."""

    name: ClassVar[str]
    keeps_history: ClassVar[bool] = True
    rescales_history: ClassVar[bool] = False

    @staticmethod
    def spring(overlap, effective_radius, effective_mass, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def dashpot(overlap, effective_radius, effective_mass, *parameters):  # pragma: no cover - abstract
        raise NotImplementedError

    @classmethod
    def parameter_names(cls):
        """The parameter names (= YAML keys), in ``spring`` signature order."""
        return tuple(inspect.signature(cls.spring).parameters)[len(LEADING_ARGUMENTS):]

    @classmethod
    def friction_index(cls):
        """The position of ``friction`` among the parameters."""
        return cls.parameter_names().index(REQUIRED_PARAMETER)

    def parameters(self):
        """The parameter values as a tuple of floats, in signature order."""
        return tuple(float(getattr(self, name)) for name in self.parameter_names())

    def spring_stiffness(self, overlap, effective_radius, effective_mass):
        """``spring`` with this instance's parameters (0 for a model without history)."""
        if not self.keeps_history:
            return 0.0
        return float(self.spring(overlap, effective_radius, effective_mass, *self.parameters()))

    def time_scale(self, law, effective_mass, effective_radius, velocity, mobility):
        """The shortest time (s) the slider resolves at an impact of ``law`` at ``velocity``
        (m/s): the spring's half period π/√(k_max μ_m) at the impact's largest overlap, and the
        dashpot's relaxation time 1/(γ μ_m); ``mobility`` μ_m (1/kg) is the inverse inertia
        of the motion the slider acts on (e.g. (1 + 1/f)/m_eff for the slip of solid spheres)."""
        overlap = impact_overlap(law, effective_mass, velocity, effective_radius)
        k = self.spring_stiffness(overlap, effective_radius, effective_mass)
        gamma = float(self.dashpot(overlap, effective_radius, effective_mass, *self.parameters()))
        times = [3.141592653589793 / (k * mobility) ** 0.5] if k > 0 else []
        if gamma > 0:
            times.append(1.0 / (gamma * mobility))
        return min(times, default=float("inf"))

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        for function in ("spring", "dashpot"):
            names = tuple(inspect.signature(getattr(cls, function)).parameters)
            if names[:len(LEADING_ARGUMENTS)] != LEADING_ARGUMENTS:
                raise TypeError(f"{cls.__name__}.{function} must start with ({', '.join(LEADING_ARGUMENTS)})")
            if names[len(LEADING_ARGUMENTS):] != cls.parameter_names():
                raise TypeError(f"{cls.__name__}.{function} must take the parameters of {cls.__name__}.spring")
        if getattr(cls, "name", None) and REQUIRED_PARAMETER not in cls.parameter_names():
            raise TypeError(f"{cls.__name__} must have a {REQUIRED_PARAMETER!r} parameter (the Coulomb coefficient)")


class TangentialModel(SliderModel):
    """A tangential (sliding friction) sub-model: resists the contact points' slip
    v_t − (R_i ω_i + R_j ω_j) × n."""


class RollingModel(SliderModel):
    """A rolling-resistance sub-model: resists the rolling velocity R_eff (ω_i − ω_j) × n."""


def constant_spring(overlap, effective_radius, effective_mass, stiffness, damping, friction):
    """``spring`` of a sub-model with a constant ``stiffness`` (N/m): parameters (stiffness,
    damping, friction)."""
    return stiffness + 0.0 * overlap


def constant_dashpot(overlap, effective_radius, effective_mass, stiffness, damping, friction):
    """``dashpot`` of a sub-model with a constant ``damping`` (N s/m): parameters (stiffness,
    damping, friction)."""
    return damping + 0.0 * overlap


def impact_overlap(law, effective_mass, velocity, effective_radius=None):
    """The largest overlap (m) of an elastic impact of ``law`` at ``velocity`` (m/s): where its
    elastic energy reaches ½ m_eff v² (m_eff in kg; R_eff in m for a law that declares it).
    Memoised on disk (``granflow.cache``, keyed on the law, its parameters, the impact and the
    code), so that a later run does not import scipy.optimize for it (about 0.5 s of a run's
    start)."""
    from granflow import cache
    from granflow.contact.base import ContactLaw

    fields = {"law": f"{type(law).__module__}.{type(law).__qualname__}",
              "parameters": [repr(value) for value in law.parameters()], "velocity": repr(velocity),
              "effective_mass": repr(effective_mass), "effective_radius": repr(effective_radius),
              "source": cache.source_digest(type(law), ContactLaw, _largest_overlap)}
    return cache.cached_float("impact_overlap", fields,
                              lambda: _largest_overlap(law, effective_mass, velocity, effective_radius))


def _largest_overlap(law, effective_mass, velocity, effective_radius):
    """``impact_overlap``, computed: the root of the elastic energy less ½ m_eff v²."""
    from scipy.optimize import brentq  # imported on use: granflow starts without scipy

    target = 0.5 * effective_mass * velocity * velocity
    high = 1e-12
    while law.energy(high, effective_radius, effective_mass) < target:
        high *= 2.0
        if high > 1.0:
            return 1.0
    return brentq(lambda overlap: law.energy(overlap, effective_radius, effective_mass) - target, 0.0, high,
                  xtol=1e-18)


def slider_fields_doc(model):
    """``{parameter: doc}`` of a sub-model instance (for ``granflow plugins`` and the docs)."""
    return {field.name: field.metadata.get("doc", "") for field in attrs.fields(type(model))}
