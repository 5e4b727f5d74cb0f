"""Conformance checks for plugin components: run them from your own tests.

::

    from granflow.testing import check_cell, check_contact_law, check_driver, check_tangential_model

    def test_my_law_conforms():
        check_contact_law(MyLaw(stiffness=1.47e7, damping=50.0))

    def test_my_driver_conforms():
        check_driver(MyDriver(frequency=100.0))

    def test_my_friction_conforms():
        check_tangential_model(MyFriction(stiffness=1e4, damping=0.0, friction=0.5))

    def test_my_cell_conforms():  # and its walls' primitives (or check_wall_primitive alone)
        check_cell(MyCell(radius=9e-3))

Each function returns None when every check passes and raises ``ConformanceError`` (an
AssertionError, so pytest shows it as a test failure) at the first check that fails; its
``check`` attribute and the start of its message name the check, the rest gives the values.
Defaults describe the paper's grain (radius 2.3 mm, mass 6.74 mg, impact speed 0.54 m/s);
pass your own scales if your law is meant for other grains. A law written per unit size (one
declaring the reserved ``effective_radius``/``effective_mass``, ``granflow.contact.base``) is
probed at R_eff = radius and m_eff = mass, a grain against a wall.
"""
import functools

import attrs
import numpy as np

from granflow.testing_common import OVERLAP_SHARES, ConformanceError, check_numba, close, evaluate
from granflow.testing_cells import CELL_CHECKS, PRIMITIVE_CHECKS, check_cell, check_wall_primitive
from granflow.testing_submodels import SUBMODEL_CHECKS, check_rolling_model, check_tangential_model

CONTACT_LAW_CHECKS = ("fields", "zero_force", "elementwise", "no_attraction", "elastic_energy",
                      "extreme_overlap", "numba", "contact_time", "energy_conservation")
"""The contact-law checks, in the order ``check_contact_law`` runs them."""
DRIVER_CHECKS = ("properties", "motion", "position_range", "velocity", "acceleration", "peak_velocity",
                 "periodicity")
"""The driver checks, in the order ``check_driver`` runs them."""
_RATE_SHARES = np.array([-1e3, -1e2, -10.0, -1.0, -0.1, 0.0, 0.1, 1.0, 10.0, 1e2, 1e3])
"""Overlap rates probed, as multiples of the impact speed (negative: separating)."""
_IMPACT_SHARES = (0.1, 1.0, 5.0)
"""Impact speeds of the energy-conservation check, as multiples of the impact speed."""


def check_contact_law(law, radius=2.3e-3, mass=6.74e-6, velocity=0.54, numba=None):
    """Check a ContactLaw instance against the contract of ``granflow.contact.base``.

    ``radius`` (m) sets the overlaps probed (0 to radius/2), ``velocity`` (m/s) the overlap rates
    (±1000 velocity) and the impact speeds (0.1, 1 and 5 velocity), ``mass`` (kg) the effective
    mass of the impacts. ``numba``: None checks compilation if numba is installed (warns and skips
    otherwise), True requires it, False skips it. Checks, in order:

    fields
        a frozen attrs class with a ``name``; its fields are the parameters of ``normal_force``
        after (overlap, overlap_rate) and the geometry names it declares, in order;
        ``damping_parameter`` is one of them or None.
    zero_force
        F(0, 0) = 0.
    elementwise
        arrays give what scalar calls give, element by element, in any order: a pair's force
        depends only on its own overlap and rate, which with the kernel's ±normal application
        is Newton's third law.
    no_attraction
        F ≥ 0 for every probed overlap and rate, strongly separating included.
    elastic_energy
        E(0) = 0 and dE/dδ (central difference) = F(δ, 0) to 1e-6.
    extreme_overlap
        F and E finite up to δ = radius/2 at every rate; F(δ, 0) and E(δ) non-decreasing in δ.
    numba
        the class is importable by module and name, ``numba.njit(error_model="numpy",
        _nrt=False)`` compiles ``normal_force`` and ``elastic_energy`` (as the compiled backend
        does: without reference counting, so they may not allocate arrays) and,
        called with floats, they equal the numpy results to 1e-12.
    contact_time
        ``contact_time(mass, v)`` (``contact_time(mass, v, radius)`` for a law declaring
        ``effective_radius``) is positive and finite at the impact speeds.
    energy_conservation
        with the damping parameter set to 0 (a law without one must be elastic), a
        ``granflow.impact`` at each impact speed has restitution 1 within 1e-3.
    """
    cls = type(law)
    _check_fields(law)
    geometry = {"effective_radius": radius, "effective_mass": mass}
    force, energy = (functools.update_wrapper(functools.partial(method, **geometry), method)  # errors name it
                     for method in (law.force, law.energy))
    overlap_scale = 0.01 * radius
    reference = evaluate("zero_force", force, np.array([overlap_scale]), np.zeros(1))[0]
    at_zero = evaluate("zero_force", force, np.zeros(1), np.zeros(1))[0]
    if not abs(at_zero) <= 1e-12 * abs(reference):
        raise ConformanceError("zero_force", f"normal_force(0, 0) = {at_zero:.9g} N, expected 0 "
                                             f"(F({overlap_scale:g} m, 0) = {reference:g} N)")

    overlap, rate = (a.ravel() for a in np.meshgrid(OVERLAP_SHARES * radius, _RATE_SHARES * velocity))
    forces = evaluate("elementwise", force, overlap, rate)
    scalar = np.array([evaluate("elementwise", force, float(d), float(r)) for d, r in zip(overlap, rate)])
    reverse = evaluate("elementwise", force, overlap[::-1].copy(), rate[::-1].copy())[::-1]
    if np.shape(forces) != overlap.shape:
        raise ConformanceError("elementwise", f"normal_force on arrays of shape {overlap.shape} gave shape "
                                              f"{np.shape(forces)}")
    for name, other in (("scalar calls", scalar), ("the reversed arrays", reverse)):
        bad = ~close(forces, other, 1e-12)
        if bad.any():
            k = int(np.argmax(bad))
            raise ConformanceError("elementwise", f"normal_force on arrays differs from {name}: at overlap "
                                                  f"{overlap[k]:g} m, rate {rate[k]:g} m/s, {forces[k]:.9g} vs "
                                                  f"{other[k]:.9g} N")

    if (forces < 0.0).any():  # NaN is left to the extreme_overlap check
        k = int(np.argmin(np.where(forces < 0.0, forces, 0.0)))
        raise ConformanceError("no_attraction", f"normal_force({overlap[k]:g} m, {rate[k]:g} m/s) = "
                                                f"{forces[k]:.9g} N < 0 (the force must be clipped at zero)")

    _check_energy(force, energy, OVERLAP_SHARES[1:] * radius)
    _check_extreme(force, energy, overlap, rate, forces, OVERLAP_SHARES * radius)
    if numba is not False:
        points = {cls.normal_force: [(0.01 * radius, 0.5 * velocity), (0.0, 0.0), (1e-3 * radius, -velocity)],
                  cls.elastic_energy: [(0.01 * radius,), (0.0,)]}
        check_numba(cls, points, law.arguments(radius, mass), required=numba is True)
    _check_impacts(law, mass, velocity, radius)


def check_driver(driver, duration=None, samples=200001):
    """Check a Driver instance against the contract of ``granflow.drive.base``.

    ``duration`` (s): the span [0, duration] sampled with ``samples`` times; default two periods
    (1 s for an infinite period). Pass a shorter one for a driver defined only over a finite
    record. Tolerances are relative to ``stroke`` and ``peak_velocity``. Checks, in order:

    properties
        period > 0 (inf allowed), stroke and peak_velocity finite and ≥ 0.
    motion
        ``motion`` of a time array gives three finite arrays of its shape; of a float, three
        scalars equal to the array values.
    position_range
        0 ≤ z_b ≤ stroke (to 1e-9 stroke).
    velocity
        at every sample u_b equals the forward or the backward difference of z_b over a step of
        1e-6 τ (τ = stroke / peak_velocity), to 1e-4 peak_velocity; one side suffices, so a_b
        may jump (the value at a jump is one of its one-sided limits).
    acceleration
        a_b likewise against the differences of u_b, to 1e-4 peak_velocity² / stroke.
        Both also require continuity: between neighbouring samples z_b (u_b) changes by no more
        than max |u_b| (max |a_b|) times the interval allows, so z_b and u_b cannot jump.
    peak_velocity
        max |u_b| sampled is within 1 % of peak_velocity, never above it.
    periodicity
        if the span exceeds a finite period: z_b and u_b at t + period equal those at t, to 1e-6
        stroke and 1e-6 peak_velocity (a_b may jump, e.g. at the edges of a tap).
    """
    period, stroke, peak = (_property(driver, name) for name in ("period", "stroke", "peak_velocity"))
    if not (period > 0) or not (np.isfinite(stroke) and stroke >= 0) or not (np.isfinite(peak) and peak >= 0):
        raise ConformanceError("properties", f"need period > 0, finite stroke >= 0 and peak_velocity >= 0; got "
                                             f"period = {period:.9g} s, stroke = {stroke:.9g} m, "
                                             f"peak_velocity = {peak:.9g} m/s")
    span = float(duration) if duration is not None else (2.0 * period if np.isfinite(period) else 1.0)
    t = np.linspace(0.0, span, samples)
    z, u, a = _motion(driver, t)
    for k in (0, samples // 3, samples - 1):
        single = _motion(driver, float(t[k]))
        if any(np.ndim(x) != 0 for x in single) or not np.allclose(single, (z[k], u[k], a[k]), rtol=1e-12, atol=0):
            raise ConformanceError("motion", f"motion({t[k]:.9g}) = {single!r} is not three scalars equal to the "
                                             f"array values {(float(z[k]), float(u[k]), float(a[k]))}")

    tolerance = 1e-9 * stroke
    if z.min() < -tolerance or z.max() > stroke + tolerance:
        k = int(np.argmin(z)) if z.min() < -tolerance else int(np.argmax(z))
        raise ConformanceError("position_range", f"z_b({t[k]:g} s) = {z[k]:.9g} m is outside "
                                                 f"[0, stroke = {stroke:.9g} m]")
    tau = stroke / peak if peak > 0 else span  # the motion's time scale, s
    step = 1e-6 * tau
    inner = slice(1, -1)  # both one-sided differences stay inside [0, span]
    ahead, behind = _motion(driver, t[inner] + step), _motion(driver, t[inner] - step)
    for name, i, scale, units in (("velocity", 0, peak, "m/s"),
                                  ("acceleration", 1, peak * peak / stroke if stroke else 0.0, "m/s2")):
        value, derivative = (z, u)[i][inner], (u, a)[i][inner]
        forward, backward = (ahead[i] - value) / step, (value - behind[i]) / step
        error = np.minimum(np.abs(forward - derivative), np.abs(backward - derivative))
        if error.max() > 1e-4 * scale:
            k = int(np.argmax(error))
            raise ConformanceError(name, f"at t = {t[inner][k]:g} s the {name} is {derivative[k]:.9g} {units} but "
                                         f"the one-sided differences give {forward[k]:.9g} and {backward[k]:.9g} "
                                         f"(step {step:.3g} s, allowed {1e-4 * scale:.3g})")
        values, rates = (z, u)[i], (u, a)[i]
        change, bound = np.abs(np.diff(values)), 1.001 * np.abs(rates).max() * np.diff(t) + 1e-12 * scale * tau
        if (change > bound).any():  # a jump between samples: more change than the largest rate allows
            k = int(np.argmax(change - bound))
            raise ConformanceError(name, f"{('z_b', 'u_b')[i]} jumps by {change[k]:.9g} between t = {t[k]:g} and "
                                         f"{t[k + 1]:g} s, more than max |{('u_b', 'a_b')[i]}| allows")
    top = np.abs(u).max()
    if top > peak * (1 + 1e-6) or top < 0.99 * peak:
        raise ConformanceError("peak_velocity", f"max |u_b| over [0, {span:g} s] is {top:.9g} m/s, "
                                                f"peak_velocity is {peak:.9g} m/s")
    if np.isfinite(period) and span > period:
        t = t[t <= span - period]
        later = _motion(driver, t + period)[:2]
        for name, now, then, scale in zip(("z_b", "u_b"), (z[: len(t)], u[: len(t)]), later, (stroke, peak)):
            error = np.abs(then - now)
            if error.max() > 1e-6 * scale:
                k = int(np.argmax(error))
                raise ConformanceError("periodicity", f"{name}({t[k]:g} s + period) = {then[k]:.9g} differs from "
                                                      f"{name}({t[k]:g} s) = {now[k]:.9g} (period {period:.9g} s)")


def _check_fields(law):
    cls = type(law)
    if not attrs.has(cls):
        raise ConformanceError("fields", f"{cls.__name__} is not an attrs class (decorate it with @attrs.frozen)")
    fields = tuple(f.alias for f in attrs.fields(cls) if f.init)
    names, geometry = cls.parameter_names(), cls.geometry_names()
    if fields != names:
        after = ", ".join(("overlap", "overlap_rate", *geometry))
        raise ConformanceError("fields", f"{cls.__name__}'s fields {fields} must equal the parameters of "
                                         f"normal_force after ({after}): {names}")
    if not isinstance(getattr(cls, "name", None), str) or not cls.name.isidentifier():
        raise ConformanceError("fields", f"{cls.__name__}.name must be an identifier, "
                                         f"got {getattr(cls, 'name', None)!r}")
    if cls.damping_parameter is not None and cls.damping_parameter not in names:
        raise ConformanceError("fields", f"damping_parameter {cls.damping_parameter!r} is not a parameter {names}")
    if fields:
        try:
            setattr(law, attrs.fields(cls)[0].name, getattr(law, attrs.fields(cls)[0].name))
        except attrs.exceptions.FrozenInstanceError:
            pass
        else:
            raise ConformanceError("fields", f"{cls.__name__} is not frozen (use @attrs.frozen)")


def _check_energy(force, energy, overlap):
    """The elastic_energy check: ``force(δ, rate)`` and ``energy(δ)`` the law's, geometry bound."""
    energy_at_zero = evaluate("elastic_energy", energy, np.zeros(1))[0]
    if energy_at_zero != 0.0:
        raise ConformanceError("elastic_energy", f"elastic_energy(0) = {energy_at_zero:.9g} J, expected 0")
    h = 1e-4 * overlap
    slope = (evaluate("elastic_energy", energy, overlap + h)
             - evaluate("elastic_energy", energy, overlap - h)) / (2.0 * h)
    elastic = evaluate("elastic_energy", force, overlap, np.zeros_like(overlap))
    bad = ~close(slope, elastic, 1e-6)
    if bad.any():
        k = int(np.argmax(bad))
        raise ConformanceError("elastic_energy", f"at overlap {overlap[k]:g} m, d(elastic_energy)/d(overlap) = "
                                                 f"{slope[k]:.9g} N but normal_force(overlap, 0) = {elastic[k]:.9g} N")


def _check_extreme(force, energy, overlap, rate, forces, grid):
    """The extreme_overlap check: ``forces`` = ``force(overlap, rate)``, ``grid`` the overlaps."""
    energies = evaluate("extreme_overlap", energy, grid)
    if not np.isfinite(forces).all():
        k = int(np.argmax(~np.isfinite(forces)))
        raise ConformanceError("extreme_overlap", f"normal_force({overlap[k]:g} m, {rate[k]:g} m/s) = {forces[k]} N")
    if not np.isfinite(energies).all():
        k = int(np.argmax(~np.isfinite(energies)))
        raise ConformanceError("extreme_overlap", f"elastic_energy({grid[k]:g} m) = {energies[k]} J")
    elastic = evaluate("extreme_overlap", force, grid, np.zeros_like(grid))
    for name, values, units in (("normal_force(overlap, 0)", elastic, "N"), ("elastic_energy", energies, "J")):
        falls = np.diff(values) < -1e-12 * np.abs(values).max()
        if falls.any():
            k = int(np.argmax(falls))
            raise ConformanceError("extreme_overlap", f"{name} falls from {values[k]:.9g} {units} at overlap "
                                                      f"{grid[k]:g} m to {values[k + 1]:.9g} {units} at "
                                                      f"{grid[k + 1]:g} m")


def _check_impacts(law, mass, velocity, radius):
    """The contact_time and energy_conservation checks (m_eff = ``mass`` kg, R_eff = ``radius`` m
    for a law that declares it)."""
    from granflow.contact.impact import impact

    speeds = [share * velocity for share in _IMPACT_SHARES]
    geometry = (radius,) if "effective_radius" in type(law).geometry_names() else ()
    for speed in speeds:
        t_c = evaluate("contact_time", law.contact_time, mass, speed, *geometry)
        if not (np.isfinite(t_c) and t_c > 0):
            arguments = ", ".join([f"{mass:g} kg", f"{speed:g} m/s", *(f"{r:g} m" for r in geometry)])
            raise ConformanceError("contact_time", f"contact_time({arguments}) = {t_c:.9g} s")
    name = type(law).damping_parameter
    elastic = law.with_parameters(**{name: 0.0}) if name else law
    for speed in speeds:
        try:
            restitution = impact(elastic, speed, mass, effective_radius=radius).restitution
        except Exception as exc:
            raise ConformanceError("energy_conservation", f"impact at {speed:g} m/s failed: "
                                                          f"{type(exc).__name__}: {exc}") from None
        if not abs(restitution - 1.0) <= 1e-3:
            without = f"with {name} = 0" if name else "(no damping_parameter: the law must be elastic)"
            raise ConformanceError("energy_conservation", f"restitution {restitution:.6f} at {speed:g} m/s {without}, "
                                                          f"expected 1 within 1e-3")


def _property(driver, name):
    try:
        return float(getattr(driver, name))
    except Exception as exc:
        raise ConformanceError("properties", f"{name}: {type(exc).__name__}: {exc}") from None


def _motion(driver, t):
    result = evaluate("motion", driver.motion, t)
    if not (isinstance(result, tuple) and len(result) == 3):
        raise ConformanceError("motion", f"motion(t) must return (z_b, u_b, a_b), got {type(result).__name__}")
    arrays = tuple(np.asarray(x, dtype=float) for x in result)
    if any(x.shape != np.shape(t) or not np.isfinite(x).all() for x in arrays):
        finite = [bool(np.isfinite(x).all()) for x in arrays]
        raise ConformanceError("motion", f"motion(t) for t of shape {np.shape(t)} gave shapes "
                                         f"{[x.shape for x in arrays]}, all finite: {finite}")
    return arrays if np.ndim(t) else result


__all__ = ["ConformanceError", "check_contact_law", "check_driver", "check_tangential_model", "check_rolling_model",
           "check_cell", "check_wall_primitive", "CONTACT_LAW_CHECKS", "DRIVER_CHECKS", "SUBMODEL_CHECKS",
           "CELL_CHECKS", "PRIMITIVE_CHECKS"]
