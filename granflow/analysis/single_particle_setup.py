"""Inputs of the single-particle analysis, validated: the base (a driver), the contact law, the
start and the limits of one interaction (definitions in ``granflow.analysis.single_particle``)."""
import math

import attrs
import numpy as np

from granflow.contact.base import ContactLaw
from granflow.drive.base import Driver
from granflow.drive.sine import Sine
from granflow.drive.static import Static
from granflow.errors import InputError
from granflow.registry import get_registry

STANDARD_GRAVITY = 9.81
"""Gravitational acceleration in m/s² used when ``gravity=True``."""

PAPER_STIFFNESS = 1.47e7
"""Hertz stiffness K of the paper's contact, N m^-3/2 (the default ``stiffness``)."""

PAPER_MASS = 6.74e-6
"""Grain mass of the paper, kg (the default ``mass``)."""

MAX_BASE_PERIODS = 20.0
"""Default time limit of one interaction, in base periods; a grain still interacting then is captured."""

START_CONVENTIONS = ("base", "stroke_top")
"""Named start heights: on the base surface at the start, or at the top of the stroke."""

ATOL_FRACTION = 1e-12
"""Absolute tolerances of the contact integration, as fractions of the overlap scale v t_c (m)
and of the incoming speed v (m/s)."""


@attrs.frozen(eq=False)
class Dynamics:
    """What every interaction of one study shares: the base ``driver``, the contact ``law`` (its
    ``parameters`` unpacked), the grain ``mass`` (kg) and ``gravity`` g (m/s², downwards)."""

    driver: Driver
    law: ContactLaw
    mass: float
    gravity: float
    parameters: tuple = attrs.field(init=False)

    @parameters.default
    def _parameters(self):
        """The law's arguments after (overlap, overlap_rate): m_eff = m where it declares it (a law
        that needs the grain's radius, e.g. ``hertz_material``, is a one-line error: the study has none)."""
        return tuple(self.law.arguments(effective_mass=self.mass))

    def overlap_acceleration(self, base_acceleration, overlap, rate):
        """d²δ/dt² = a_b + g − F(δ, dδ/dt)/m in m/s², F = 0 where δ ≤ 0 (the contact equation
        of both contact integrators; floats or arrays alike). ``base_acceleration`` a_b in m/s²,
        ``overlap`` δ in m, ``rate`` dδ/dt in m/s."""
        touching = overlap > 0.0
        force = self.law.normal_force(overlap * touching, rate, *self.parameters) * touching
        return base_acceleration + self.gravity - force / self.mass


@attrs.frozen(eq=False)
class Setup:
    """One interaction, validated. Times are the driver's (s): the grain starts at
    ``start_time`` at ``start_height`` (m) moving down at ``incoming_velocity`` (m/s); it is
    captured if still interacting at ``end_time``. ``period`` (s) sets the trajectory sampling;
    contact times (s) are the law's at the incoming speed and at the fastest possible impact;
    ``atol`` the contact integration's absolute tolerances (m, m/s)."""

    dynamics: Dynamics
    start_time: float
    start_height: float
    incoming_velocity: float
    end_time: float
    period: float
    reference_contact_time: float
    fastest_contact_time: float
    atol: tuple


def make_dynamics(driver, law, mass, gravity):
    """The validated Dynamics (``gravity`` a bool: g = ``STANDARD_GRAVITY`` or 0)."""
    if not isinstance(driver, Driver):
        raise InputError(f"driver must be a granflow Driver (a registered driver component), got {driver!r}")
    if not isinstance(gravity, bool):
        raise InputError(f"gravity must be true or false, got {gravity!r}")
    return Dynamics(driver, law, positive("mass", mass), STANDARD_GRAVITY if gravity else 0.0)


def make_setup(dynamics, incoming_velocity, phase, start_height, time_limit=None):
    """The Setup of a grain arriving at ``incoming_velocity`` (m/s) at start phase ``phase``
    (rad: the start is at time phase/2π of a base period) from ``start_height`` (a convention
    name, None or a height in m); ``time_limit`` in s (default ``MAX_BASE_PERIODS`` periods)."""
    incoming_velocity = positive("incoming_velocity", incoming_velocity)
    phase = finite("phase", phase)
    driver, g = dynamics.driver, dynamics.gravity
    period = float(driver.period)
    if time_limit is None:
        if not math.isfinite(period):
            raise InputError(f"time_limit: needed for the driver {driver.name!r}, which has no period")
        time_limit = MAX_BASE_PERIODS * period
    time_limit = positive("time_limit", time_limit)
    if not math.isfinite(period):
        if phase != 0.0:
            raise InputError(f"phase must be 0 for the driver {driver.name!r}, which has no period; got {phase!r}")
        period = time_limit / MAX_BASE_PERIODS
    start_time = phase / (2.0 * math.pi) * period
    height = _start_height(start_height, driver, start_time)
    fastest = incoming_velocity + driver.peak_velocity + math.sqrt(2.0 * g * (height + driver.stroke))
    reference_time = dynamics.law.contact_time(dynamics.mass, incoming_velocity)
    return Setup(dynamics=dynamics, start_time=start_time, start_height=height, incoming_velocity=incoming_velocity,
                 end_time=start_time + time_limit, period=period, reference_contact_time=reference_time,
                 fastest_contact_time=dynamics.law.contact_time(dynamics.mass, fastest),
                 atol=(ATOL_FRACTION * incoming_velocity * reference_time, ATOL_FRACTION * incoming_velocity))


def paper_base(frequency, rms_velocity, driver, time_limit):
    """(driver, time_limit) from either ``driver`` or the paper's sine of ``frequency`` (Hz) and
    ``rms_velocity`` v_b (m/s; 0 gives a static base with a time limit of ``MAX_BASE_PERIODS``
    periods of ``frequency``)."""
    if driver is not None:
        if frequency is not None or rms_velocity is not None:
            raise InputError("give the base either as driver or as frequency and rms_velocity, not both")
        return driver, time_limit
    if frequency is None or rms_velocity is None:
        raise InputError("give the base as driver, or as frequency and rms_velocity")
    frequency = positive("frequency", frequency)
    if finite("rms_velocity", rms_velocity) < 0.0:
        raise InputError(f"rms_velocity must be >= 0, got {rms_velocity!r}")
    if rms_velocity == 0.0:
        return Static(), MAX_BASE_PERIODS / frequency if time_limit is None else time_limit
    return Sine(frequency=frequency, rms_velocity=float(rms_velocity)), time_limit


def make_contact_law(name, stiffness=None, law_parameters=()):
    """The contact law: ``name`` itself if it is a ContactLaw instance (no other parameters
    allowed), else the registered law ``name`` built with ``stiffness`` (N m^-3/2, default
    ``PAPER_STIFFNESS``, given only if the law has that parameter) and the ``law_parameters``
    dict; InputError if it does not fit."""
    parameters = dict(law_parameters)
    if isinstance(name, ContactLaw):
        if stiffness is not None or parameters:
            raise InputError(f"contact law {name.name!r} is given as an instance: set its parameters there, "
                             f"not as keywords")
        return name
    if not isinstance(name, str):
        raise InputError(f"law must be a ContactLaw or a registered contact-law name, got {name!r}")
    cls = get_registry().get("contact_law", name)
    names = cls.parameter_names()
    if "stiffness" in names:
        parameters["stiffness"] = PAPER_STIFFNESS if stiffness is None else stiffness
    unknown = sorted(set(parameters) - set(names))
    if unknown:
        raise InputError(f"contact law {name!r} has no parameter {unknown[0]!r} (its parameters: "
                         f"{', '.join(names)})")
    missing = [key for key in names if key not in parameters]
    if missing:
        raise InputError(f"contact law {name!r} needs parameter {missing[0]!r}")
    return cls(**parameters)


def _start_height(start_height, driver, start_time):
    """The start height in m from a convention name, None or a number (checked against the base)."""
    surface = driver.scalar_motion(start_time)[0]
    if start_height is None or start_height == "base":
        return surface
    if start_height == "stroke_top":
        return float(driver.stroke)
    if isinstance(start_height, str):
        raise InputError(f"start_height must be None, a height in m or one of {', '.join(START_CONVENTIONS)}; "
                         f"got {start_height!r}")
    height = finite("start_height", start_height)
    if height < surface:
        raise InputError(f"start_height {height!r} m lies below the base, which is at {surface!r} m at the start")
    return height


def positive(name, value):
    """``value`` as a float, InputError naming ``name`` unless it is a finite number > 0."""
    value = finite(name, value)
    if value <= 0.0:
        raise InputError(f"{name} must be > 0, got {value!r}")
    return value


def finite(name, value):
    """``value`` as a float, InputError naming ``name`` unless it is a finite number."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{name} must be finite, got {value!r}")
    return float(value)
