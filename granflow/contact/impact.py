"""Binary impact measurement: one head-on collision integrated with a production integrator.

The two bodies are reduced to their relative coordinate: an effective mass m_eff meeting a
fixed surface at speed v, overlap δ(0) = 0 and dδ/dt(0) = v. The collision is followed until
the force has returned to zero, the bodies have separated (δ < 0) and flown freely for a few
steps.
"""
import attrs
import numpy as np

from granflow.integrate import make_integrator

_BISECTIONS = 60
_MAX_CONTACT_TIMES = 50
_FREE_STEPS = 10
"""Steps of free flight after separation before the outgoing velocity is read: a multistep
scheme (Gear) carries the contact in its derivative history for a few steps after it ends."""


@attrs.frozen
class ImpactResult:
    """What one binary impact gives: restitution (−v_out/v_in), contact time (s, until the
    force returns to zero), maximum overlap (m), the time step used (s) and the steps taken."""

    restitution: float
    contact_time: float
    max_overlap: float
    dt: float
    steps: int


def impact(law, velocity, effective_mass, integrator="velocity_verlet", dt=None):
    """Integrate one head-on collision of ``law`` (a ContactLaw instance) at ``velocity`` m/s.

    ``effective_mass`` in kg (m for a grain on a wall, m/2 for two equal grains); ``dt`` in s,
    ``None`` for 1/100 of the law's estimated contact time. The contact time is located inside
    the last step by cubic Hermite interpolation of δ(t), so it is not quantised to dt.
    """
    if dt is None:
        dt = law.contact_time(effective_mass, velocity) / 100.0
    stepper = make_integrator(integrator) if isinstance(integrator, str) else integrator
    params = law.parameters()

    def force(overlap, rate):
        touching = overlap >= 0.0  # the first touch (δ = 0, approaching) already feels a dashpot
        return np.where(touching, law.normal_force(np.where(touching, overlap, 0.0), rate, *params), 0.0)

    def acceleration(x, v, t):
        return -force(x, v) / effective_mass

    x, v, t = np.zeros(1), np.full(1, float(velocity)), 0.0
    stepper.start(x, v, t, dt, acceleration)
    max_overlap, contact_time, steps, free_steps = 0.0, None, 0, 0
    limit = _MAX_CONTACT_TIMES * law.contact_time(effective_mass, velocity) / dt
    while steps < limit:
        x0, v0 = x[0], v[0]
        stepper.step(x, v, t, dt, acceleration)
        t += dt
        steps += 1
        max_overlap = max(max_overlap, x[0])
        if contact_time is None and force(x, v)[0] <= 0.0:
            contact_time = t - dt + _end_within_step(x0, v0, x[0], v[0], dt, force)
        elif contact_time is not None and x[0] < 0.0:  # separated; now fly free
            free_steps += 1
            if free_steps > _FREE_STEPS:
                return ImpactResult(float(-v[0] / velocity), float(contact_time), float(max_overlap), dt, steps)
    raise RuntimeError(f"impact at {velocity} m/s did not end within {steps} steps")


def _end_within_step(x0, v0, x1, v1, dt, force):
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
