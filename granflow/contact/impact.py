"""Binary impact measurement: one head-on collision integrated with a production integrator,
and the arguments and result of an oblique one.

Head-on (``impact``): the two bodies are reduced to their relative coordinate, an effective
mass m_eff meeting a fixed surface at speed v, overlap δ(0) = 0 and dδ/dt(0) = v. The collision
is followed until the force has returned to zero, the bodies have separated (δ < 0) and flown
freely for a few steps.

Oblique, or with tangential/rolling sub-models: ``granflow.contact.oblique_impact.oblique_impact`` runs
it on granflow's own engine (a ``Simulation``, which this module may not import: the config
schema and the time step import it, see ``tests/unit/test_code_shape.py``); here are its
checked arguments (``oblique_arguments``) and the result's fields. ``pair="grain_base"``: one
grain of mass m = m_eff and radius r meets the static flat base at normal speed v_n, tangential
speed v_t (along +x) and spin ω (about +y, signed so that ω r = v_t is rolling).
``pair="grain_grain"``: two equal grains (mass m = 2 m_eff each) meet with relative normal speed
v_n and relative tangential speed v_t, each spinning at ω (centrally symmetric: v_2 = −v_1,
ω_2 = ω_1; rolling is v_t = 2 ω r). The contact points' slip is u = v_t − ω r (base) or
v_t − 2 ω r (grains), and β = −u_out/u_in the tangential restitution (``oblique_theory``).
"""
import math

import attrs
import numpy as np

from granflow.config.fields import parse_number
from granflow.contact.friction import ContactFriction
from granflow.contact.submodel import RollingModel, SliderModel, TangentialModel
from granflow.errors import ConfigError, NumericalError
from granflow.integrate import make_integrator

_BISECTIONS = 60
MAX_CONTACT_TIMES = 50
FREE_STEPS = 10
"""Steps of free flight after separation before the outgoing velocity is read: a multistep
scheme (Gear) carries the contact in its derivative history for a few steps after it ends."""
MIN_CONTACT_STEPS = 5
"""``impact`` refuses a dt above t_c / MIN_CONTACT_STEPS: a contact resolved by fewer steps
gives no meaningful restitution (at t_c/2 Kuwabara–Kono at the paper's damping gives e ≈ 3)."""
MAX_CONTACT_STEPS = 10**6
"""``impact`` refuses a dt below t_c / MAX_CONTACT_STEPS: the impact would take hours."""


OBLIQUE_KEYWORDS = ("tangential_velocity", "angular_velocity", "tangential", "rolling", "radius", "inertia_factor",
                    "pair", "backend")
"""``oblique_impact``'s keyword-only arguments (the rest are ``impact``'s)."""
IMPACT_PAIRS = ("grain_base", "grain_grain")
"""What meets in an engine impact: a grain and the static flat base, or two equal grains."""
BACKENDS = ("auto", "numba", "numpy")
DEFAULT_INERTIA_FACTOR = 0.4
"""I = f m r² of a solid sphere (``grains.inertia_factor``'s default)."""


@attrs.frozen
class ImpactResult:
    """What one binary impact gives: restitution (−v_out/v_in of the normal velocity), contact
    time (s, until the normal force returns to zero), maximum overlap (m), the time step used (s)
    and the steps taken; for an oblique impact also the outgoing tangential velocity (m/s; two
    grains: relative), the outgoing spin (rad/s; two grains: each grain's) and the tangential
    restitution β = −u_out/u_in of the contact points' slip (nan without incoming slip)."""

    restitution: float
    contact_time: float
    max_overlap: float
    dt: float
    steps: int
    tangential_velocity: float = 0.0
    angular_velocity: float = 0.0
    tangential_restitution: float = attrs.field(default=math.nan, eq=attrs.cmp_using(eq=lambda a, b: a == b or (
        math.isnan(a) and math.isnan(b))), hash=False)  # nan (no incoming slip) equals nan: results stay comparable


def impact(law, velocity, effective_mass, integrator="velocity_verlet", dt=None, effective_radius=None):
    """Integrate one head-on collision of ``law`` (a ContactLaw instance) at ``velocity`` m/s.

    ``effective_mass`` in kg (m for a grain on a wall, m/2 for two equal grains, m_i m_j/(m_i +
    m_j) in general); ``effective_radius`` R_eff in m (r on a wall, R_i R_j/(R_i + R_j) between
    two grains), required by a law that declares it (``ContactLaw.geometry_names``) and unused
    by the others; ``dt`` in s, ``None`` for 1/100 of the law's estimated contact time. The
    contact time is located inside the last step by cubic Hermite interpolation of δ(t), so it
    is not quantised to dt.

    A ConfigError (naming ``velocity``, ``effective_mass``, ``effective_radius``, ``dt`` or the
    damping parameter) if a value is not positive and finite (or R_eff is missing), if dt is not
    within t_c / MAX_CONTACT_STEPS to t_c / MIN_CONTACT_STEPS, or if the damping's time scale is
    shorter than dt (``unresolved_damping``); a NumericalError if the collision does not end
    within 50 contact times.
    """
    velocity, effective_mass, effective_radius = impact_scales(velocity, effective_mass, effective_radius)
    t_c = contact_time(law, effective_mass, velocity, effective_radius)
    if dt is None:
        dt = t_c / 100.0
    dt = parse_number(dt, "dt", minimum=0, exclusive_minimum=True)
    check_time_step(dt, t_c, t_c, "t_c")
    check_damping(law, effective_mass, velocity, dt, effective_radius)
    return integrate_impact(law, velocity, effective_mass, integrator, dt, effective_radius)


def impact_scales(velocity, effective_mass, effective_radius=None):
    """(v in m/s, m_eff in kg, R_eff in m or None) checked positive and finite (ConfigError
    naming ``velocity``, ``effective_mass`` or ``effective_radius``)."""
    velocity = parse_number(velocity, "velocity", minimum=0, exclusive_minimum=True)
    effective_mass = parse_number(effective_mass, "effective_mass", minimum=0, exclusive_minimum=True)
    if effective_radius is not None:
        effective_radius = parse_number(effective_radius, "effective_radius", minimum=0, exclusive_minimum=True)
    return velocity, effective_mass, effective_radius


def check_damping(law, effective_mass, velocity, dt, effective_radius=None):
    """ConfigError naming the law's damping parameter (or ``dt``) if dt (s) does not resolve it
    (m_eff in kg, v in m/s, R_eff in m for a law that declares it)."""
    unresolved = unresolved_damping(law, effective_mass, velocity, dt, "lower the damping, or dt", effective_radius)
    if unresolved:
        raise ConfigError(law.damping_parameter or "dt", unresolved)


def check_time_step(dt, t_c, shortest, what):
    """ConfigError naming ``dt`` unless t_c / MAX_CONTACT_STEPS <= dt <= shortest / MIN_CONTACT_STEPS
    (``shortest`` the shortest time scale, s, ``what`` its name)."""
    if not t_c / MAX_CONTACT_STEPS <= dt <= shortest / MIN_CONTACT_STEPS:
        resolves = (f"resolves the contact (t_c = {t_c:.3g} s) in {t_c / dt:.3g} steps" if what == "t_c" else
                    f"resolves the {what} ({shortest:.3g} s; t_c = {t_c:.3g} s) in {shortest / dt:.3g} steps")
        raise ConfigError("dt", f"{dt:g} s {resolves}; use {MIN_CONTACT_STEPS} to {MAX_CONTACT_STEPS:g} steps, dt = "
                                f"{t_c / MAX_CONTACT_STEPS:.3g} to {shortest / MIN_CONTACT_STEPS:.3g} s")


@attrs.frozen
class ObliqueArguments:
    """``oblique_impact``'s oblique arguments, checked: v_t (m/s), ω (rad/s), the pair's ContactFriction,
    the grain radius (m, None if not given), f, the pair type and the backend."""

    tangential_velocity: float
    angular_velocity: float
    friction: ContactFriction
    radius: float
    inertia_factor: float
    pair: str
    backend: str

    def effective_radius(self):
        """R_eff (m) of the pair (``pair_effective_radius``)."""
        return pair_effective_radius(self.radius, self.pair)

    def slip(self, tangential_velocity, angular_velocity):
        """The contact points' slip u = v_t − ω r (base) or v_t − 2 ω r (two grains), m/s."""
        if angular_velocity == 0.0:
            return tangential_velocity
        return tangential_velocity - (2.0 if self.pair == "grain_grain" else 1.0) * angular_velocity * self.radius


def pair_effective_radius(radius, pair):
    """R_eff (m) of an engine impact's ``pair`` of grains of ``radius`` (m): r on the base, r/2
    between the two equal grains (None without a radius)."""
    if radius is None:
        return None
    return radius / 2.0 if pair == "grain_grain" else radius


def oblique_arguments(tangential_velocity=0.0, angular_velocity=0.0, tangential=None, rolling=None, radius=None,
                      inertia_factor=DEFAULT_INERTIA_FACTOR, pair="grain_base", backend="auto"):
    """ObliqueArguments from ``oblique_impact``'s keywords (``OBLIQUE_KEYWORDS``): v_t (m/s) and ω
    (rad/s) finite; ``tangential``/``rolling`` a sub-model instance, its YAML mapping or None;
    ``radius`` (m, > 0; required with a sub-model or a spin); f in (0, 1]; ``pair`` one of
    ``IMPACT_PAIRS``; ``backend`` one of ``BACKENDS``. A ConfigError naming the keyword (a
    sub-model's parameter as ``tangential.friction``) otherwise."""
    tangential_velocity = parse_number(tangential_velocity, "tangential_velocity")
    angular_velocity = parse_number(angular_velocity, "angular_velocity")
    if pair not in IMPACT_PAIRS:
        raise ConfigError("pair", f"must be one of {', '.join(IMPACT_PAIRS)} (a grain on the static base, two equal "
                                  f"grains), got {pair!r}")
    if backend not in BACKENDS:
        raise ConfigError("backend", f"must be one of {', '.join(BACKENDS)}, got {backend!r}")
    inertia_factor = parse_number(inertia_factor, "inertia_factor", minimum=0, maximum=1, exclusive_minimum=True)
    friction = ContactFriction(_submodel(tangential, "tangential", TangentialModel, "tangential_model"),
                               _submodel(rolling, "rolling", RollingModel, "rolling_model"))
    if radius is not None:
        radius = parse_number(radius, "radius", minimum=0, exclusive_minimum=True)
    elif friction.active or angular_velocity != 0.0:
        raise ConfigError("radius", "missing (the grain radius, m: required with a tangential or rolling sub-model "
                                    "or a spin)")
    return ObliqueArguments(tangential_velocity, angular_velocity, friction, radius, inertia_factor, pair, backend)


def _submodel(value, path, base, kind):
    """A sub-model instance from an instance of ``base`` or its YAML mapping (None: absent)."""
    if value is None or isinstance(value, base):
        return value
    if isinstance(value, SliderModel):
        raise ConfigError(path, f"must be a {base.__name__.replace('Model', '').lower()} sub-model, got "
                                f"{type(value).__name__} {value.name!r}")
    from granflow.config.fields import build_component

    return build_component(kind, value, path)


def integrate_impact(law, velocity, effective_mass, integrator, dt, effective_radius=None):
    """``impact`` without its checks (``calibrate`` brackets dampings beyond the resolved range):
    ``velocity`` (m/s), ``effective_mass`` (kg) and ``dt`` (s) positive floats, ``effective_radius``
    (m) one for a law that declares it."""
    stepper = make_integrator(integrator) if isinstance(integrator, str) else integrator
    params = law.arguments(effective_radius, effective_mass)

    def force(overlap, rate):
        touching = overlap >= 0.0  # the first touch (δ = 0, approaching) already feels a dashpot
        return np.where(touching, law.normal_force(np.where(touching, overlap, 0.0), rate, *params), 0.0)

    def acceleration(x, v, t):
        return -force(x, v) / effective_mass

    x, v, t = np.zeros(1), np.full(1, float(velocity)), 0.0
    stepper.start(x, v, t, dt, acceleration)
    max_overlap, ended, steps, free_steps = 0.0, None, 0, 0
    limit = MAX_CONTACT_TIMES * contact_time(law, effective_mass, velocity, effective_radius) / dt
    while steps < limit:
        x0, v0 = x[0], v[0]
        stepper.step(x, v, t, dt, acceleration)
        t += dt
        steps += 1
        max_overlap = max(max_overlap, x[0])
        if ended is None and force(x, v)[0] <= 0.0:
            ended = t - dt + end_within_step(x0, v0, x[0], v[0], dt, force)
        elif ended is not None and x[0] < 0.0:  # separated; now fly free
            free_steps += 1
            if free_steps > FREE_STEPS:
                return ImpactResult(float(-v[0] / velocity), float(ended), float(max_overlap), dt, steps)
    raise NumericalError(f"impact at {velocity} m/s did not end within {steps} steps ({MAX_CONTACT_TIMES} contact "
                         f"times)")


def contact_time(law, effective_mass, velocity, effective_radius=None):
    """``law.contact_time(effective_mass, velocity)`` in s (m_eff in kg, v in m/s), with
    ``effective_radius`` R_eff (m) as third argument for a law that declares it (and only then:
    a law without it keeps its two-argument ``contact_time``). A ConfigError naming
    ``effective_radius`` if such a law gets None; one (no key path) naming the law's parameters
    if the time is not a positive finite number (a parameter out of range)."""
    law.geometry(effective_radius, effective_mass)  # a ConfigError if a declared value is missing
    radius = (effective_radius,) if "effective_radius" in law.geometry_names() else ()
    try:
        t_c = float(law.contact_time(effective_mass, velocity, *radius))
    except (OverflowError, ZeroDivisionError, ValueError):
        t_c = math.nan
    if not (math.isfinite(t_c) and t_c > 0.0):
        where = "".join(f", R_eff = {value:g} m" for value in radius)
        raise ConfigError("", f"the contact time of {law!r} at {velocity:g} m/s with m_eff = {effective_mass:g} kg"
                              f"{where} is not a positive finite number: a parameter is out of range")
    return t_c


def damping_time(law, effective_mass, velocity, effective_radius=None):
    """The time scale m_eff / c of the law's damping, s (inf without damping): c (N s/m) is
    ∂F/∂(dδ/dt) at the largest overlap of an elastic impact at ``velocity`` (m/s), where
    ½ m_eff v² is stored elastically; an explicit step longer than it cannot follow the dashpot.
    ``effective_radius`` (m): for a law that declares it."""
    params = law.arguments(effective_radius, effective_mass)
    overlap = elastic_max_overlap(law, effective_mass, velocity, effective_radius)
    damping = (law.normal_force(overlap, velocity, *params) - law.normal_force(overlap, 0.0, *params)) / velocity
    return effective_mass / damping if damping > 0.0 else math.inf


def elastic_max_overlap(law, effective_mass, velocity, effective_radius=None):
    """The overlap (m) at which the law's elastic energy equals ½ m_eff v² (bisection; R_eff in
    m for a law that declares it)."""
    params = law.arguments(effective_radius, effective_mass)

    def stored(overlap):
        return law.elastic_energy(overlap, *params)

    t_c = contact_time(law, effective_mass, velocity, effective_radius)
    energy, high = 0.5 * effective_mass * velocity**2, max(velocity * t_c, math.ulp(0.0))
    for _ in range(2100):  # doublings from the smallest float to the largest
        if not stored(high) < energy:
            break
        high *= 2.0
    low = 0.0
    for _ in range(_BISECTIONS):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if stored(mid) < energy else (low, mid)
    return high


def unresolved_damping(law, effective_mass, velocity, dt, remedy, effective_radius=None):
    """None if a step ``dt`` (s) resolves the law's damping at ``velocity`` (m/s), else the
    reason, as text ending in ``remedy`` (what to lower) "below" the damping time: dt above
    ``damping_time`` gives garbage (a restitution of 3e4 at a Kuwabara–Kono damping of 1e9, an
    energy balance missing by 16 times the base work). m_eff in kg, R_eff in m (for a law that
    declares it)."""
    tau = damping_time(law, effective_mass, velocity, effective_radius)
    if dt <= tau:
        return None
    return (f"the damping time m_eff/c = {tau:.3g} s (at an impact of {velocity:g} m/s) is shorter than the time step "
            f"{dt:.3g} s, which cannot resolve it: {remedy} below {tau:.3g} s")


def end_within_step(x0, v0, x1, v1, dt, force):
    """Time after the step's start at which the force first vanishes (bisection on a Hermite
    interpolant of the overlap between (x0, v0) and (x1, v1))."""
    lo, hi = 0.0, dt
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        s = mid / dt
        h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
        overlap = h00 * x0 + h10 * dt * v0 + h01 * x1 + h11 * dt * v1
        d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
        rate = (d00 * x0 + d01 * x1) / dt + d10 * v0 + d11 * v1
        if force(np.array([overlap]), np.array([rate]))[0] > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
