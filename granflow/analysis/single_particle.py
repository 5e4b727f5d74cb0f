"""One grain meeting the vibrating base (paper section 2.3, eq. 2–6; Warr & Huntley 1995).

The grain is a point at height z (m) above the base plane of eq. 3,
z_b(t) = a (1 − sin(ωt + φ)), 0 ≤ z_b ≤ 2a, and obeys eq. 5 with any registered contact law,

    d²z/dt² = F(δ, dδ/dt) / m − g,   δ = z_b − z (overlap, m),   dδ/dt = u_b − dz/dt (m/s),

with F applied only while δ > 0 (elastic Hertz and g = 0 by default, as in the paper; ``gravity``
switches on g = 9.81 m/s² downwards). The grain starts at ``start_height`` moving down at the
incoming speed v (so v⁻ = −v).

Integration. Between contacts the motion is a free flight known in closed form, and so is the
base; the next touch (δ = 0 crossing upward) is located exactly by splitting time at the zeros of
d²δ/dt² = a_b + g (where the base acceleration balances gravity), so that δ has at most one
extremum per piece, and root-finding on each monotonic piece: no touch, however grazing, is
missed. Each contact is integrated with ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10, step
at most 1/20 of the Hertz contact time at the fastest possible impact) in the relative variables
(δ, dδ/dt), with events for the end of the contact (δ = 0 crossing downward) and for the
overlap maxima. The clipped force of a dissipative law may vanish slightly before δ returns to
zero; integrating on until δ = 0 keeps any re-loading in between, so an *episode* is an interval
of positive overlap (for elastic Hertz the two ends coincide). ``phase_map`` integrates the
contacts of all its starts together with a vectorised fixed-step RK4 instead (same flights,
same episodes; agreement with the solve_ivp path is a test).

Apparent restitution (eq. 6). The interaction ends the first time the grain is in free flight,
moving up, at or above the start height: it crosses the start height upward, or leaves the base
above it. v⁺ is the free-flight speed referred to the start height, √(w² + 2g(z − h)) for a
grain leaving at height z with upward speed w (just w when g = 0), and e_a = −v⁺/v⁻ = v⁺/v.

Start conventions (PHYSICS.md, ambiguity 2): ``start_height=None`` (or ``"base"``) starts the
grain on the base surface at t = 0, z = z_b(0) = a(1 − sin φ) (the reading under which the
paper's sequence type I → type II → extended appears as v grows); ``"stroke_top"`` starts it at
2a; a float is a height in m in eq. 3's coordinates (it must not lie below z_b(0)).

Collision type, from the contact episodes of the interaction: one episode is type I, two are
type II; ``EXTENDED_MIN_EPISODES`` (3) or more, or a total contact time above
``EXTENDED_CONTACT_TIME_FACTOR`` (3) times the Hertz contact time at the incoming speed, is
extended type II. A grain that has not finished its interaction within ``MAX_BASE_PERIODS`` (20)
base periods is *captured*: ``captured=True``, ``collision_type="extended_II"`` and e_a = NaN.
"""
import math

import attrs
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from granflow.contact.base import ContactLaw
from granflow.diagnostics.collision_types import (COLLISION_TYPES, EXTENDED_CONTACT_TIME_FACTOR,  # noqa: F401
                                                  EXTENDED_MIN_EPISODES, TYPE_II_EPISODES, collision_type)
from granflow.drive.sine import Sine
from granflow.errors import InputError, NumericalError
from granflow.registry import get_registry

STANDARD_GRAVITY = 9.81
"""Gravitational acceleration in m/s² used when ``gravity=True``."""

PAPER_STIFFNESS = 1.47e7
"""Hertz stiffness K of the paper's contact, N m^-3/2 (the default ``stiffness``)."""

PAPER_MASS = 6.74e-6
"""Grain mass of the paper, kg (the default ``mass``)."""

MAX_BASE_PERIODS = 20.0
"""Time limit of one interaction, in base periods; a grain still interacting then is captured."""

START_CONVENTIONS = ("base", "stroke_top")
"""Named start heights: on the base surface at t = 0, or at the top of the stroke (2a)."""

RTOL = 1e-10
"""Relative tolerance of the contact integration."""

ATOL_FRACTION = 1e-12
"""Absolute tolerances of the contact integration, as fractions of the overlap scale v t_c (m)
and of the incoming speed v (m/s)."""

STEPS_PER_CONTACT_TIME = 20
"""The contact integration's largest step is the Hertz contact time at the fastest possible
impact divided by this number."""

SAMPLES_PER_PERIOD = 400
"""Free-flight trajectory samples per base period (the trajectory is exact between them)."""


@attrs.frozen
class Episode:
    """One contact episode: overlap positive from ``start`` to ``end`` (s); ``max_overlap`` in m."""

    start: float
    end: float
    max_overlap: float

    @property
    def duration(self):
        """Contact duration in s."""
        return self.end - self.start


@attrs.frozen(eq=False)
class Trajectory:
    """Sampled motion: time (s), grain height z (m), grain velocity dz/dt (m/s), base height z_b (m).

    Free flights are sampled ``SAMPLES_PER_PERIOD`` times per base period, contacts at the
    integrator's steps; samples at the joins repeat."""

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    base_position: np.ndarray


@attrs.frozen(eq=False)
class SingleParticleResult:
    """Outcome of one grain–base interaction (see the module docstring for the definitions).

    Velocities in m/s, heights in m, times in s. ``hertz_contact_time`` is the law's estimated
    contact time at the incoming speed, the yardstick of the extended-type-II threshold.
    ``trajectory`` is None for the interactions of a phase map (not recorded).
    """

    incoming_velocity: float
    outgoing_velocity: float
    apparent_restitution: float
    collision_type: str
    captured: bool
    episodes: tuple
    start_height: float
    hertz_contact_time: float
    trajectory: Trajectory

    @property
    def contact_time(self):
        """Total contact time of all episodes in s."""
        return sum(episode.duration for episode in self.episodes)

    @property
    def type_code(self):
        """Integer code of ``collision_type``: 1 (I), 2 (II), 3 (extended II)."""
        return COLLISION_TYPES.index(self.collision_type) + 1


@attrs.frozen
class _Base:
    """Eq. 3 with amplitude a (m, 0 for a static base), angular frequency ω (rad/s), phase φ (rad).

    a and ω come from the ``Sine`` driver (``_make_setup``). The position, velocity and
    acceleration are written out here rather than taken from ``Sine.motion`` because they are
    the scalar callbacks of brentq and solve_ivp: ``Sine.motion`` evaluates all three through
    numpy arrays (about 2 µs a call against 0.1–0.2 µs), which makes the study 35–50 % slower
    for bit-identical results. A static base (v_b = 0, which ``Sine`` rejects) is a = 0."""

    amplitude: float
    omega: float
    phase: float

    def position(self, t):
        """z_b in m."""
        return self.amplitude * (1.0 - np.sin(self.omega * t + self.phase))

    def velocity(self, t):
        """u_b in m/s."""
        return -self.amplitude * self.omega * np.cos(self.omega * t + self.phase)

    def acceleration(self, t):
        """d²z_b/dt² in m/s² (scalar t; math for speed in the force callback)."""
        return self.amplitude * self.omega**2 * math.sin(self.omega * t + self.phase)

    def balance_times(self, t0, t1, gravity):
        """Sorted times in (t0, t1) where the base acceleration equals −gravity (d²δ/dt² = 0)."""
        peak = self.amplitude * self.omega**2
        if peak <= gravity:
            return []
        first = math.asin(-gravity / peak)
        times = []
        for angle in (first, math.pi - first):
            k = math.ceil((self.omega * t0 + self.phase - angle) / (2.0 * math.pi))
            t = (angle + 2.0 * math.pi * k - self.phase) / self.omega
            while t < t1:
                if t > t0:
                    times.append(t)
                t += 2.0 * math.pi / self.omega
        return sorted(times)


@attrs.frozen
class _Flight:
    """Free flight from time t0 (s) at height z0 (m) with velocity w0 (m/s) under gravity g (m/s²)."""

    t0: float
    z0: float
    w0: float
    gravity: float

    def position(self, t):
        tau = t - self.t0
        return self.z0 + self.w0 * tau - 0.5 * self.gravity * tau * tau

    def velocity(self, t):
        return self.w0 - self.gravity * (t - self.t0)

    def rising_crossing(self, height):
        """First time ≥ t0 at which the grain is at or above ``height`` moving up; None if never."""
        if self.w0 > 0.0 and self.z0 >= height:
            return self.t0
        if self.z0 >= height:
            return None
        if self.gravity == 0.0:
            return self.t0 + (height - self.z0) / self.w0 if self.w0 > 0.0 else None
        discriminant = self.w0**2 - 2.0 * self.gravity * (height - self.z0)
        if self.w0 <= 0.0 or discriminant < 0.0:
            return None
        return self.t0 + (self.w0 - math.sqrt(discriminant)) / self.gravity

    def speed_at(self, height):
        """Speed in m/s the flight has at ``height`` (energy conservation; ≥ 0)."""
        return math.sqrt(max(self.w0**2 + 2.0 * self.gravity * (self.z0 - height), 0.0))


@attrs.frozen
class _Setup:
    """Everything one interaction needs, validated; built once and reused by the phase map."""

    base: _Base
    law: ContactLaw
    mass: float
    gravity: float
    start_height: float
    incoming_velocity: float
    time_limit: float
    reference_contact_time: float
    fastest_contact_time: float
    atol: tuple


def single_particle(incoming_velocity, frequency, rms_velocity, phase=0.0, start_height=None,
                    gravity=False, law="hertz", stiffness=None, mass=PAPER_MASS, **law_parameters):
    """Integrate one grain meeting the base of eq. 3 and classify the interaction.

    ``incoming_velocity`` v (m/s, > 0) is the grain's downward speed at the start; ``frequency``
    in Hz; ``rms_velocity`` v_b in m/s (a = √2 v_b/ω; 0 gives a static base at z_b = 0);
    ``phase`` φ in rad; ``start_height`` None/"base" (on the base at t = 0), "stroke_top" (2a)
    or a height in m; ``gravity`` adds g = 9.81 m/s² downwards; ``law`` a ContactLaw instance
    or a registered contact-law name whose parameters are ``stiffness`` (N m^-3/2 for
    Hertz-type laws, default ``PAPER_STIFFNESS``, given only to laws that have it) and
    ``law_parameters``; ``mass`` in kg. Thresholds: one episode is type I,
    two type II, three or more or a total contact time above 3× the Hertz contact time at v
    extended type II; a grain not released within 20 base periods is captured (e_a NaN).
    Returns a ``SingleParticleResult``; raises InputError (or its ConfigError) on bad input.
    """
    setup = _make_setup(incoming_velocity, frequency, rms_velocity, phase, start_height, gravity,
                        make_contact_law(law, stiffness, law_parameters), mass)
    return _interact(setup, record=True)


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


def _make_setup(incoming_velocity, frequency, rms_velocity, phase, start_height, gravity, law, mass):
    """Validate the inputs and derive the base, start height, tolerances and limits."""
    incoming_velocity = _positive("incoming_velocity", incoming_velocity)
    frequency = _positive("frequency", frequency)
    mass = _positive("mass", mass)
    phase = _finite("phase", phase)
    if not isinstance(gravity, bool):
        raise InputError(f"gravity must be true or false, got {gravity!r}")
    if _finite("rms_velocity", rms_velocity) < 0.0:
        raise InputError(f"rms_velocity must be >= 0, got {rms_velocity!r}")
    if rms_velocity > 0.0:
        drive = Sine(frequency=frequency, rms_velocity=float(rms_velocity), phase=phase)
        base = _Base(drive.a, drive.omega, phase)
    else:
        base = _Base(0.0, 2.0 * math.pi * frequency, phase)
    g = STANDARD_GRAVITY if gravity else 0.0
    height = _start_height(start_height, base)
    fastest = incoming_velocity + base.amplitude * base.omega + math.sqrt(2.0 * g * (height + 2.0 * base.amplitude))
    reference_time = law.contact_time(mass, incoming_velocity)
    return _Setup(base=base, law=law, mass=mass, gravity=g, start_height=height,
                  incoming_velocity=incoming_velocity, time_limit=MAX_BASE_PERIODS / frequency,
                  reference_contact_time=reference_time,
                  fastest_contact_time=law.contact_time(mass, fastest),
                  atol=(ATOL_FRACTION * incoming_velocity * reference_time, ATOL_FRACTION * incoming_velocity))


def _start_height(start_height, base):
    """The start height in m from a convention name, None or a number (checked against z_b(0))."""
    surface = float(base.position(0.0))
    if start_height is None or start_height == "base":
        return surface
    if start_height == "stroke_top":
        return 2.0 * base.amplitude
    if isinstance(start_height, str):
        raise InputError(f"start_height must be None, a height in m or one of {', '.join(START_CONVENTIONS)}; "
                         f"got {start_height!r}")
    height = _finite("start_height", start_height)
    if height < surface:
        raise InputError(f"start_height {height!r} m lies below the base, which is at {surface!r} m at t = 0")
    return height


def _positive(name, value):
    value = _finite(name, value)
    if value <= 0.0:
        raise InputError(f"{name} must be > 0, got {value!r}")
    return value


def _finite(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{name} must be finite, got {value!r}")
    return float(value)


def _interact(setup, record):
    """Run one interaction, integrating each contact with solve_ivp; returns the result."""
    samples = _Samples(setup.base, SAMPLES_PER_PERIOD * setup.base.omega / (2.0 * math.pi)) if record else None
    process = _interaction(setup, samples)
    try:
        request = next(process)
        while True:
            request = process.send(_contact(setup, *request, samples))
    except StopIteration as finished:
        return finished.value


def _interaction(setup, samples):
    """The interaction as a generator, independent of how contacts are integrated.

    It yields a contact request (start time in s, overlap rate in m/s) and expects back
    (Episode, following Flight), or (None, None) if the contact outlasted the time limit; it
    returns the SingleParticleResult. Free flights are resolved here, in closed form."""
    base, height = setup.base, setup.start_height
    flight = _Flight(0.0, height, -setup.incoming_velocity, setup.gravity)
    episodes = []
    pressing = _starts_on_base(setup) and float(base.velocity(0.0)) + setup.incoming_velocity > 0.0
    time, outcome = 0.0, "touch" if pressing else None
    while True:
        if outcome is None:
            time, outcome = _flight_end(setup, flight)
            if samples:
                samples.add_flight(flight, time)
            if outcome != "touch":
                return _result(setup, episodes, samples, flight.speed_at(height) if outcome == "leave" else None)
        episode, flight = yield time, float(base.velocity(time)) - flight.velocity(time)
        if episode is None:
            return _result(setup, episodes, samples, None)
        episodes.append(episode)
        outcome = None


def _starts_on_base(setup):
    """Whether the grain starts on the base surface (zero overlap at t = 0)."""
    return setup.start_height == float(setup.base.position(0.0))


def _flight_end(setup, flight):
    """(time in s, outcome) of a free flight: "touch" (the base), "leave" (at or above the start
    height moving up, ending the interaction) or "limit" (the time limit)."""
    leave = flight.rising_crossing(setup.start_height)
    horizon = setup.time_limit if leave is None else min(leave, setup.time_limit)
    touch = _next_touch(setup.base, flight, horizon)
    if touch is not None:
        return touch, "touch"
    return horizon, "leave" if leave is not None and leave <= setup.time_limit else "limit"


def _next_touch(base, flight, horizon):
    """First time in (t0, horizon] at which the overlap δ = z_b − z crosses zero upward; None if none.

    Between consecutive zeros of d²δ/dt² = a_b + g the rate dδ/dt is monotonic, so δ is unimodal
    there: each piece is split at its extremum and the crossing is bracketed exactly. A flight
    that starts at zero overlap (just after a contact) is not re-touched at its first instant."""
    def overlap(t):
        return float(base.position(t)) - flight.position(t)

    def rate(t):
        return float(base.velocity(t)) - flight.velocity(t)

    knots = [flight.t0, *base.balance_times(flight.t0, horizon, flight.gravity), horizon]
    for lo, hi in zip(knots[:-1], knots[1:]):
        turn = [_root(rate, lo, hi)] if rate(lo) * rate(hi) < 0.0 else []
        for a, b in zip([lo, *turn], [*turn, hi]):
            if rate(a) + rate(b) <= 0.0 or overlap(b) <= 0.0:
                continue
            if overlap(a) < 0.0:
                return _root(overlap, a, b)
            if a > flight.t0:
                return a
    return None


def _root(function, lo, hi):
    """The root of ``function`` bracketed by [lo, hi], to machine precision."""
    return brentq(function, lo, hi, xtol=1e-15, rtol=4.0 * np.finfo(float).eps)


def _contact(setup, start, rate, samples):
    """Integrate one contact from its first touch at ``start`` (s, overlap rate ``rate`` m/s)
    until the overlap returns to zero.

    Returns (Episode, the free flight that follows), or (None, None) if the contact outlasts the
    time limit."""
    base, mass, g = setup.base, setup.mass, setup.gravity
    normal_force, parameters = setup.law.normal_force, setup.law.parameters()

    def rhs(t, y):
        force = normal_force(y[0], y[1], *parameters) if y[0] > 0.0 else 0.0
        return (y[1], base.acceleration(t) + g - force / mass)

    def separation(t, y):
        return y[0]

    def overlap_peak(t, y):
        return y[1]

    separation.terminal, separation.direction = True, -1.0
    overlap_peak.direction = -1.0
    solution = solve_ivp(rhs, (start, setup.time_limit), (0.0, rate), method="DOP853", rtol=RTOL,
                         atol=setup.atol, max_step=setup.fastest_contact_time / STEPS_PER_CONTACT_TIME, events=(separation, overlap_peak))
    if solution.status < 0:
        raise NumericalError(f"contact integration failed at t = {solution.t[-1]!r} s: {solution.message}")
    if samples:
        samples.add_contact(solution.t, solution.y)
    if solution.status == 0:
        return None, None
    peaks = solution.y_events[1][:, 0] if len(solution.t_events[1]) else solution.y[0]
    return _separation(setup, start, solution.t_events[0][0], solution.y_events[0][0], np.max(peaks))


def _separation(setup, start, end, state, max_overlap):
    """(Episode, following Flight) of a contact from ``start`` to ``end`` (s) that ends in
    ``state`` = (overlap δ ≈ 0 in m, overlap rate in m/s), with its largest overlap in m."""
    base, (overlap, rate) = setup.base, state
    flight = _Flight(float(end), float(base.position(end) - overlap), float(base.velocity(end) - rate), setup.gravity)
    return Episode(float(start), float(end), float(max_overlap)), flight


def _result(setup, episodes, samples, outgoing_speed):
    """The SingleParticleResult of a finished interaction (``outgoing_speed`` None if captured)."""
    captured = outgoing_speed is None
    outgoing = math.nan if captured else outgoing_speed
    return SingleParticleResult(
        incoming_velocity=setup.incoming_velocity, outgoing_velocity=outgoing,
        apparent_restitution=outgoing / setup.incoming_velocity,
        collision_type=classify(episodes, setup.reference_contact_time, captured), captured=captured,
        episodes=tuple(episodes), start_height=setup.start_height,
        hertz_contact_time=setup.reference_contact_time,
        trajectory=samples.trajectory() if samples else None)


def classify(episodes, reference_contact_time, captured=False):
    """Collision type ("I", "II" or "extended_II") of a sequence of Episodes (thresholds in
    ``granflow.diagnostics.collision_types``; s)."""
    return collision_type(len(episodes), sum(e.duration for e in episodes), reference_contact_time, captured)


class _Samples:
    """Collects the trajectory: free flights sampled at ``rate`` samples/s, contacts at the
    integrator's steps."""

    def __init__(self, base, rate):
        self.base, self.rate = base, rate
        self.times, self.positions, self.velocities = [], [], []

    def add_flight(self, flight, end):
        """Samples of a free flight from its start to ``end`` (s)."""
        t = np.linspace(flight.t0, end, max(2, math.ceil((end - flight.t0) * self.rate) + 1))
        self._add(t, flight.position(t), flight.velocity(t))

    def add_contact(self, t, state):
        """Contact steps at times ``t`` (s) with ``state`` = (overlap δ in m, rate dδ/dt in m/s)."""
        self._add(t, self.base.position(t) - state[0], self.base.velocity(t) - state[1])

    def _add(self, t, position, velocity):
        self.times.append(t)
        self.positions.append(position)
        self.velocities.append(velocity)

    def trajectory(self):
        """The collected samples as a Trajectory."""
        t = np.concatenate(self.times)
        return Trajectory(time=t, position=np.concatenate(self.positions),
                          velocity=np.concatenate(self.velocities), base_position=self.base.position(t))


BATCH_STEPS_PER_CONTACT_TIME = 50
"""Fixed steps per Hertz contact time (at the fastest possible impact) of the batch integrator."""

BATCH_BISECTIONS = 50
"""Bisections locating the end of a contact inside the last fixed step."""

DEFAULT_VELOCITY_RATIOS = np.linspace(0.1, 1.4, 100)
"""Default incoming speeds of the phase map, v / v_b (v_b the RMS base velocity)."""

DEFAULT_PHASES = np.linspace(0.0, 2.0 * np.pi, 72, endpoint=False)
"""Default start phases φ of the phase map, rad (5° apart)."""


@attrs.frozen(eq=False)
class PhaseMap:
    """e_a and collision type over (v/v_b, φ); arrays are indexed [velocity, phase].

    ``velocity_ratios`` v/v_b (v_b the RMS base velocity), ``phases`` φ in rad,
    ``apparent_restitution`` e_a (NaN where captured), ``type_code`` 1/2/3 (COLLISION_TYPES),
    ``episodes`` contact-episode counts, ``captured`` booleans, ``start_weights`` the relative
    arrival rate of each start (see ``phase_map``).
    """

    velocity_ratios: np.ndarray
    phases: np.ndarray
    apparent_restitution: np.ndarray
    type_code: np.ndarray
    episodes: np.ndarray
    captured: np.ndarray
    start_weights: np.ndarray

    @property
    def phase_averaged_restitution(self):
        """e_a averaged uniformly over φ for each v (captured starts left out)."""
        return np.nanmean(self.apparent_restitution, axis=1)

    @property
    def flux_weighted_restitution(self):
        """e_a averaged over φ weighted by the arrival rate ``start_weights`` (captured left out)."""
        valid = np.isfinite(self.apparent_restitution) & (self.start_weights > 0.0)
        weights = np.where(valid, self.start_weights, 0.0)
        total = weights.sum(axis=1)
        weighted = np.where(valid, self.apparent_restitution, 0.0) * weights
        return np.divide(weighted.sum(axis=1), total, out=np.full(total.shape, np.nan), where=total > 0.0)


def phase_map(frequency, rms_velocity, velocity_ratios=DEFAULT_VELOCITY_RATIOS, phases=DEFAULT_PHASES,
              start_height=None, gravity=False, law="hertz", stiffness=None, mass=PAPER_MASS, **law_parameters):
    """e_a and collision type of ``single_particle`` over incoming speed v = ratio · v_b and phase φ.

    Arguments as for ``single_particle`` (``rms_velocity`` must be > 0 here; ``velocity_ratios``
    are v/v_b, ``phases`` in rad). The contacts of all starts are integrated together by a
    fixed-step vectorised RK4 (``BATCH_STEPS_PER_CONTACT_TIME`` steps per contact time, the end
    located by Hermite interpolation), validated against the solve_ivp path in the tests.

    Phase averages: a grain crossing a *fixed* start height at a random time meets it at a
    uniformly distributed phase, so the uniform φ-average is the random-arrival value for a
    float or "stroke_top" start. For the "base" start the start surface moves with the base,
    and a stream of grains falling at v reaches it at a rate ∝ max(v + u_b(0), 0): that is
    ``start_weights`` and the flux-weighted average (starts the base runs away from get
    weight 0). For a fixed start the weights are uniform and the two averages coincide.
    """
    if _finite("rms_velocity", rms_velocity) <= 0.0:
        raise InputError(f"phase_map needs rms_velocity > 0, got {rms_velocity!r}")
    ratios = _grid("velocity_ratios", velocity_ratios)
    phases = _grid("phases", phases, positive=False)
    contact_law = make_contact_law(law, stiffness, law_parameters)
    setups = [_make_setup(ratio * rms_velocity, frequency, rms_velocity, phase, start_height, gravity, contact_law, mass)
              for ratio in ratios for phase in phases]
    results = _interact_batch(setups)
    shape = (ratios.size, phases.size)

    def field(values, dtype):
        return np.array(values, dtype=dtype).reshape(shape)

    return PhaseMap(
        velocity_ratios=ratios, phases=phases,
        apparent_restitution=field([r.apparent_restitution for r in results], float),
        type_code=field([r.type_code for r in results], np.int8),
        episodes=field([len(r.episodes) for r in results], np.int32),
        captured=field([r.captured for r in results], bool),
        start_weights=field([_arrival_weight(setup) for setup in setups], float))


def _arrival_weight(setup):
    """Relative rate at which a stream falling at v reaches the start (m/s; see ``phase_map``)."""
    surface_velocity = float(setup.base.velocity(0.0)) if _starts_on_base(setup) else 0.0
    return max(setup.incoming_velocity + surface_velocity, 0.0)


def _grid(name, values, positive=True):
    """A validated 1-D float array of grid values (finite; > 0 if ``positive``)."""
    try:
        array = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numbers, got {values!r}") from None
    if array.size == 0:
        raise InputError(f"{name} must hold at least one value")
    if not np.all(np.isfinite(array)) or (positive and np.any(array <= 0.0)):
        raise InputError(f"{name} must be finite{' and > 0' if positive else ''}, got {values!r}")
    return array


def _interact_batch(setups):
    """Run many interactions (sharing one law and mass) at once; returns their results in order."""
    processes = [_interaction(setup, None) for setup in setups]
    results = [None] * len(setups)
    batch = _ContactBatch(setups[0].law, setups[0].mass)

    def forward(index, reply):
        try:
            request = processes[index].send(reply)
        except StopIteration as finished:
            results[index] = finished.value
        else:
            batch.add(index, setups[index], *request)

    for index in range(len(setups)):
        forward(index, None)
    while batch:
        for index, reply in batch.step():
            forward(index, reply)
    return results


class _ContactBatch:
    """Contacts of many interactions advanced together by classical RK4 with fixed steps.

    State per contact (numpy columns): time t (s), overlap δ (m), rate dδ/dt (m/s), step (s),
    base amplitude (m), ω (rad/s), φ (rad), gravity (m/s²), time limit (s), start (s), max δ (m).
    """

    COLUMNS = ("t", "overlap", "rate", "step", "amplitude", "omega", "phase", "gravity", "limit", "start", "peak")

    def __init__(self, law, mass):
        self.normal_force, self.parameters, self.mass = law.normal_force, law.parameters(), mass
        self.rows = {name: np.empty(0) for name in self.COLUMNS}
        self.indices = np.empty(0, dtype=int)
        self.setups = {}
        self.pending = []

    def __bool__(self):
        return bool(self.pending) or self.indices.size > 0

    def add(self, index, setup, start, rate):
        """Queue the contact of interaction ``index`` starting at ``start`` (s) with rate (m/s)."""
        base = setup.base
        self.setups[index] = setup
        self.pending.append((index, (start, 0.0, rate, setup.fastest_contact_time / BATCH_STEPS_PER_CONTACT_TIME,
                                     base.amplitude, base.omega, base.phase, setup.gravity, setup.time_limit,
                                     start, 0.0)))

    def step(self):
        """Advance every contact one step; returns [(index, reply)] for the contacts that ended
        ((Episode, Flight)) or ran out of time ((None, None)), and drops them."""
        self._merge_pending()
        rows = self.rows
        overlap0, rate0 = rows["overlap"], rows["rate"]
        overlap, rate = self._rk4(rows["t"], overlap0, rate0, rows["step"])
        rows["t"] = rows["t"] + rows["step"]
        rows["peak"] = np.maximum(rows["peak"], overlap)
        ended = overlap <= 0.0
        expired = ~ended & (rows["t"] >= rows["limit"])
        replies = self._ended(ended, overlap0, rate0, overlap, rate)
        replies += [(int(index), (None, None)) for index in self.indices[expired]]
        rows["overlap"], rows["rate"] = overlap, rate
        self._keep(~(ended | expired))
        return replies

    def _ended(self, ended, overlap0, rate0, overlap1, rate1):
        """Replies for the contacts whose overlap returned to zero during the last step."""
        if not np.any(ended):
            return []
        rows = {name: column[ended] for name, column in self.rows.items()}
        h = rows["step"]
        fraction = _hermite_zero(overlap0[ended], rate0[ended] * h, overlap1[ended], rate1[ended] * h)
        t0 = rows["t"] - h
        overlap, rate = self._rk4(t0, overlap0[ended], rate0[ended], fraction * h, rows)
        end = t0 + fraction * h
        return [(int(i), _separation(self.setups[int(i)], start, t, (d, r), peak))
                for i, start, t, d, r, peak in zip(self.indices[ended], rows["start"], end, overlap, rate, rows["peak"])]

    def _rk4(self, t, overlap, rate, h, rows=None):
        """One classical RK4 step of (δ, dδ/dt) of size ``h`` (s) from time ``t``."""
        rows = self.rows if rows is None else rows

        def acceleration(time, d, r):
            touching = d > 0.0
            force = np.where(touching, self.normal_force(np.where(touching, d, 0.0), r, *self.parameters), 0.0)
            base = rows["amplitude"] * rows["omega"] ** 2 * np.sin(rows["omega"] * time + rows["phase"])
            return base + rows["gravity"] - force / self.mass

        k1 = acceleration(t, overlap, rate)
        k2 = acceleration(t + 0.5 * h, overlap + 0.5 * h * rate, rate + 0.5 * h * k1)
        k3 = acceleration(t + 0.5 * h, overlap + 0.5 * h * rate + 0.25 * h * h * k1, rate + 0.5 * h * k2)
        k4 = acceleration(t + h, overlap + h * rate + 0.5 * h * h * k2, rate + h * k3)
        new_overlap = overlap + h * rate + h * h / 6.0 * (k1 + k2 + k3)
        new_rate = rate + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return new_overlap, new_rate

    def _merge_pending(self):
        if not self.pending:
            return
        indices, values = zip(*self.pending)
        columns = np.array(values, dtype=float).T
        self.indices = np.concatenate([self.indices, np.array(indices, dtype=int)])
        self.rows = {name: np.concatenate([self.rows[name], column]) for name, column in zip(self.COLUMNS, columns)}
        self.pending = []

    def _keep(self, mask):
        for index in self.indices[~mask]:
            del self.setups[int(index)]
        self.indices = self.indices[mask]
        self.rows = {name: column[mask] for name, column in self.rows.items()}


def _hermite_zero(y0, slope0, y1, slope1):
    """Fraction s in [0, 1] of a step where the cubic Hermite interpolant of y (values y0 > 0 ≥ y1,
    slopes scaled by the step) last stays positive; bisection, vectorised."""
    lo, hi = np.zeros_like(y0), np.ones_like(y0)
    for _ in range(BATCH_BISECTIONS):
        s = 0.5 * (lo + hi)
        value = (2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * slope0 \
            + (3 * s**2 - 2 * s**3) * y1 + (s**3 - s**2) * slope1
        positive = value > 0.0
        lo, hi = np.where(positive, s, lo), np.where(positive, hi, s)
    return hi
