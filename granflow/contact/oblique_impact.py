"""Oblique impacts, and impacts with tangential/rolling sub-models, on granflow's own engine.

``oblique_impact`` (``granflow.impact`` with an oblique or frictional argument) is the Python
entry point: the head-on frictionless impact is ``granflow.contact.impact.impact`` (unchanged,
bit for bit); one with a sub-model runs a ``Simulation`` with gravity 0, no side wall, a static
driver, the given backend and integrator, so it measures exactly what runs compute. (It is a
module of its own because ``granflow.contact.impact`` may not import the engine: the config
schema imports it.) The engine's slider history is first order in dt: it advances by the slip
at the integrator's predicted end-of-step velocity, a tangential dashpot of k_t dt/2, so β at
dt = t_c/100 is within a few 1e-2 of the exact stick/slip references
(``tests/integration/test_oblique_impact.py``). Velocities are read in the incidence frame
(normal +z, tangent +x); between two grains the contact normal turns during the impact by
~ v_t t_c/(2r), which the flat reduced problem of ``granflow.contact.oblique_theory`` neglects.
"""
import math

import attrs
import numpy as np

from granflow.config.fields import parse_number
from granflow.contact.impact import (DEFAULT_INERTIA_FACTOR, FREE_STEPS, MAX_CONTACT_TIMES, ImpactResult,
                                     check_damping, check_time_step, contact_time, end_within_step, impact,
                                     oblique_arguments)
from granflow.errors import ConfigError, NumericalError

MAX_OVERLAP = 0.5
"""``run.max_overlap`` of an engine impact: an overlap beyond half the radius stops it (NumericalError)."""


def oblique_impact(law, velocity, effective_mass, integrator="velocity_verlet", dt=None, *, tangential_velocity=0.0,
                   angular_velocity=0.0, tangential=None, rolling=None, radius=None,
                   inertia_factor=DEFAULT_INERTIA_FACTOR, pair="grain_base", backend="auto", effective_radius=None):
    """One impact of ``law`` (a ContactLaw instance) at normal speed ``velocity`` (m/s) with an
    incoming ``tangential_velocity`` v_t (m/s) and spin ``angular_velocity`` ω (rad/s) and the
    pair's ``tangential``/``rolling`` sub-models, each a TangentialModel / RollingModel instance
    or its YAML mapping (``{"type": "linear_history", "stiffness": 2.9e3, "damping": 0.0,
    "friction": 0.3}``); ``radius`` the grain radius (m; required with a sub-model or a spin),
    ``inertia_factor`` f (I = f m r²), ``pair`` "grain_base" (a grain of mass ``effective_mass``
    on the static base) or "grain_grain" (two equal grains of twice it, module docstring of
    ``granflow.contact.impact``), ``backend`` as ``run.backend``; ``effective_radius`` R_eff (m)
    for a law that declares it, by default the pair's (``radius`` on the base, ``radius``/2
    between the two grains; on the engine a given R_eff must be that one).

    Without a sub-model this is ``impact`` (head-on; v_t and ω pass unchanged, β = −1). With one
    the engine runs it; ``dt`` None is 1/100 of the shortest of the contact time and the
    sub-models' time scales at this impact (``dt: auto``), and dt must lie within
    t_c / MAX_CONTACT_STEPS to that scale / MIN_CONTACT_STEPS. The ImpactResult then carries the
    outgoing v_t (two grains: relative), ω (each grain's) and β. ConfigErrors name the argument
    (``tangential.friction``, ``radius``, ``dt``, the law's damping, ...)."""
    velocity = parse_number(velocity, "velocity", minimum=0, exclusive_minimum=True)
    effective_mass = parse_number(effective_mass, "effective_mass", minimum=0, exclusive_minimum=True)
    oblique = oblique_arguments(tangential_velocity, angular_velocity, tangential, rolling, radius, inertia_factor,
                                pair, backend)
    effective_radius = _effective_radius(oblique, effective_radius)
    if oblique.friction.active:
        contact_time(law, effective_mass, velocity, effective_radius)  # a ConfigError for a law out of range first
        return engine_impact(law, velocity, effective_mass, integrator, dt, oblique)
    result = impact(law, velocity, effective_mass, integrator, dt, effective_radius)
    if oblique.tangential_velocity == 0.0 and oblique.angular_velocity == 0.0:
        return result
    slip = oblique.slip(oblique.tangential_velocity, oblique.angular_velocity)
    return attrs.evolve(result, tangential_velocity=oblique.tangential_velocity,
                        angular_velocity=oblique.angular_velocity, tangential_restitution=-1.0 if slip else math.nan)


def _effective_radius(oblique, effective_radius):
    """R_eff (m) of an oblique impact: the given one, else the pair's (None without a radius);
    with a sub-model (the engine fills R_eff from the grains) a ConfigError naming
    ``effective_radius`` unless a given one is the pair's."""
    if effective_radius is None:
        return oblique.effective_radius()
    effective_radius = parse_number(effective_radius, "effective_radius", minimum=0, exclusive_minimum=True)
    pair_radius = oblique.effective_radius()
    if oblique.friction.active and not math.isclose(effective_radius, pair_radius, rel_tol=1e-12):
        raise ConfigError("effective_radius", f"{effective_radius:g} m is not the engine pair's R_eff = "
                                              f"{pair_radius:g} m (radius on the base, radius/2 between two grains)")
    return effective_radius


def engine_impact(law, velocity, effective_mass, integrator, dt, oblique):
    """``oblique_impact`` with a sub-model (``oblique`` its ObliqueArguments) on the engine: the
    checks of dt and the law's damping, then the one-grain (or two-grain) Simulation.
    The overlap and its rate are read from the state after each step, the normal force from
    the law as the kernels evaluate it (δ > 0); the outgoing velocities after the force has
    returned to zero and the bodies have flown apart freely for a few steps."""
    simulation = _impact_simulation(law, velocity, effective_mass, integrator, dt, oblique)
    effective_radius = oblique.effective_radius()
    params = law.arguments(effective_radius, effective_mass)

    def force(overlap, rate):
        touching = overlap > 0.0  # the kernels' contact test
        return np.where(touching, law.normal_force(np.where(touching, overlap, 0.0), rate, *params), 0.0)

    s, dt, grains = simulation, simulation.dt, oblique.pair == "grain_grain"
    radius = oblique.radius

    def normal_motion():  # (δ, dδ/dt) of the pair (the grain above the base, or grain 0 above grain 1)
        x, v = s.state.position, s.state.velocity
        if grains:
            d = x[0] - x[1]
            distance = float(np.sqrt(d @ d))
            return 2.0 * radius - distance, -float((v[0] - v[1]) @ d) / distance
        return radius - float(x[0, 2]), -float(v[0, 2])

    s.start_integrator()
    overlap, rate = normal_motion()
    max_overlap, ended, steps, free_steps, touched = 0.0, None, 0, 0, False
    limit = MAX_CONTACT_TIMES * contact_time(law, effective_mass, velocity, effective_radius) / dt
    while steps < limit:
        before = overlap, rate
        s.advance(1)
        steps += 1
        overlap, rate = normal_motion()
        max_overlap = max(max_overlap, overlap)
        touched = touched or overlap > 0.0
        if ended is None:
            if touched and force(np.array([overlap]), np.array([rate]))[0] <= 0.0:
                ended = (steps - 1) * dt + end_within_step(*before, overlap, rate, dt, force)
        elif overlap < 0.0:
            free_steps += 1
            if free_steps > FREE_STEPS:
                return _engine_result(s, oblique, velocity, ended, max_overlap, dt, steps)
    raise NumericalError(f"impact at {velocity} m/s did not end within {steps} steps ({MAX_CONTACT_TIMES} contact "
                         f"times)")


def _engine_result(simulation, oblique, velocity, ended, max_overlap, dt, steps):
    """The ImpactResult of an engine impact whose normal force ended at ``ended`` (s)."""
    v, spin = simulation.state.velocity, simulation.state.angular_velocity
    if oblique.pair == "grain_grain":
        normal, tangential = float(v[0, 2] - v[1, 2]), float(v[0, 0] - v[1, 0])
    else:
        normal, tangential = float(v[0, 2]), float(v[0, 0])
    spin_out = float(spin[0, 1])
    slip_in = oblique.slip(oblique.tangential_velocity, oblique.angular_velocity)
    slip_out = oblique.slip(tangential, spin_out)
    beta = -slip_out / slip_in if slip_in != 0.0 else math.nan
    return ImpactResult(normal / velocity, float(ended), float(max_overlap), dt, steps, tangential, spin_out,
                        float(beta))


def _impact_simulation(law, velocity, effective_mass, integrator, dt, oblique):
    """The Simulation of an engine impact, its grains placed touching (δ = 0) and moving."""
    import warnings

    from granflow.config.schema import PAIR_TYPES, PairContact, config_from_dict
    from granflow.integrate import make_integrator
    from granflow.simulation import Simulation
    from granflow.timestep import submodel_time_scales

    pair, radius, grains = oblique.pair, oblique.radius, oblique.pair == "grain_grain"
    mass = 2.0 * effective_mass if grains else effective_mass
    stepper = make_integrator(integrator) if isinstance(integrator, str) else attrs.evolve(integrator)
    data = {"run": {"duration": 1.0, "seed": 0, "dt": 1.0, "gravity": 0.0, "backend": oblique.backend,
                    "max_overlap": MAX_OVERLAP},
            "cell": {"radius": 4.0 * radius, "side_wall": False, "base": not grains},
            "grains": {"count": 2 if grains else 1, "radius": radius, "mass": mass, "initial_speed": 0.0,
                       "inertia_factor": oblique.inertia_factor},
            "contacts": {p: {"type": "linear", "stiffness": 1.0, "damping": 0.0} for p in PAIR_TYPES},
            "driver": {"type": "static"}, "output": {"interval": 1.0}}
    config = config_from_dict(data)
    idle = PairContact(_undamped(law), None, velocity)  # the pair types that never touch: no checks to trip
    contacts = {p: PairContact(law, None, velocity, False, oblique.friction) if p == pair else idle
                for p in PAIR_TYPES}
    config = attrs.evolve(config, pair_models={p: config.pair_models[p].with_contact(contacts[p]) for p in PAIR_TYPES},
                          integrator=stepper)
    t_c = contact_time(law, effective_mass, velocity, oblique.effective_radius())
    scales = [(scale, f"{kind} model {getattr(oblique.friction, kind).name!r} time scale")
              for scale, where, kind in submodel_time_scales(config) if where == pair]
    shortest, what = min([(t_c, "t_c"), *scales])
    if dt is None:
        dt = shortest / 100.0
    dt = parse_number(dt, "dt", minimum=0, exclusive_minimum=True)
    check_time_step(dt, t_c, shortest, what)
    check_damping(law, effective_mass, velocity, dt, oblique.effective_radius())
    config = attrs.evolve(config, run=attrs.evolve(config.run, dt=dt, duration=max(1.0, 2.0 * dt)),
                          output=attrs.evolve(config.output, interval=max(1.0, 2.0 * dt)))
    with warnings.catch_warnings():  # dt was checked above against this impact's own time scales
        warnings.filterwarnings("ignore", message=r"run\.dt = ")
        simulation = Simulation(config)
    state = simulation.state
    v_n, v_t, spin = velocity, oblique.tangential_velocity, oblique.angular_velocity
    if grains:  # grain 0 above grain 1, centrally symmetric about the contact point
        state.position[:] = [[0.0, 0.0, radius], [0.0, 0.0, -radius]]
        state.velocity[:] = [[0.5 * v_t, 0.0, -0.5 * v_n], [-0.5 * v_t, 0.0, 0.5 * v_n]]
        state.angular_velocity[:] = [[0.0, spin, 0.0], [0.0, spin, 0.0]]
    else:
        state.position[:] = [[0.0, 0.0, radius]]
        state.velocity[:] = [[v_t, 0.0, -v_n]]
        state.angular_velocity[:] = [[0.0, spin, 0.0]]
    return simulation


def _undamped(law):
    """``law`` with its damping (if it has one) set to 0."""
    if law.damping_parameter is None:
        return law
    try:
        return law.with_parameters(**{law.damping_parameter: 0.0})
    except (ConfigError, TypeError, ValueError):
        return law
