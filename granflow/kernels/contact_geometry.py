"""Contact geometry shared by both backends: the touch margin, periodic images, damping power.

Each function is elementwise: the numpy reference calls it on arrays of contacts, the compiled
kernel (``numba_backend`` compiles these very functions into it, as it does contact laws) on
one contact's numbers, so both evaluate the same expressions in the same order and agree to
the last bit. Only operators, ``np.sqrt`` and ``np.floor`` appear, which numba compiles for scalars.

The walls' geometry is ``granflow.cells.primitives``' (compiled into the kernel the same way).
The pair geometry is not here: the numpy reference forms the approach rate with ``np.einsum``,
whose summation order (chosen by numpy for the processor) differs from the kernel's sequential
sum in the last bit, and the stored reference runs pin both as they are.

Sign conventions: an overlap δ > 0 means contact; its rate dδ/dt > 0 means approach; every law
returns a repulsive force magnitude ≥ 0 along the contact normal.
"""
import numpy as np

TOUCH_MARGIN = 1.0 + 1e-12
"""Pairs with squared distance ≥ (r_i + r_j)² × TOUCH_MARGIN cannot overlap; the rest are tested
on the overlap δ = r_i + r_j − |d| > 0 (both backends, so both select the same pairs)."""


def minimum_image(d, period):
    """The component d (m) of a displacement along a periodic axis of ``period`` (m), shifted by
    whole periods into [−period/2, period/2): the nearest image's."""
    return d - period * np.floor(d / period + 0.5)


def damping_power(force, elastic_force, rate):
    """Power (W) dissipated by a contact's damping: its force (N) less the force at zero rate
    (N), times the approach rate (m/s)."""
    return (force - elastic_force) * rate
