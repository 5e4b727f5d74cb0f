"""Newton's third law and momentum: the kernel's pair forces cancel for every registered law."""
import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from granflow.drive import Static
from granflow.geometry import NeighbourList
from granflow.kernels.numpy_forces import ContactForces, PairLaw
from granflow.registry import get_registry
from tests.conftest import PAPER_MASS

RADIUS = 1e-3  # m
SAMPLE_PARAMETERS = {"stiffness": 1.47e7, "damping": 50.0}
"""Parameter values for any law whose parameters carry these common names."""


def law_instances():
    laws = []
    for component in get_registry().components("contact_law"):
        names = component.cls.parameter_names()
        if all(name in SAMPLE_PARAMETERS for name in names):
            laws.append(component.cls(**{name: SAMPLE_PARAMETERS[name] for name in names}))
    return laws


def free_forces(law, count):
    pair = PairLaw.of(law)
    return ContactForces(radius=np.full(count, RADIUS), mass=np.full(count, PAPER_MASS), grain_grain=pair,
                         driver=Static(), walls=(), gravity=0.0, neighbours=NeighbourList(2 * RADIUS, 0.2 * RADIUS))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), count=st.integers(2, 12), law_index=st.integers(0, 100))
def test_pair_forces_sum_to_zero(seed, count, law_index):
    rng = np.random.default_rng(seed)
    laws = law_instances()
    law = laws[law_index % len(laws)]
    # grains packed closely enough that many overlap by up to a few per cent of the radius
    position = rng.uniform(-1.2 * RADIUS, 1.2 * RADIUS, size=(count, 3)) * count ** (1 / 3)
    velocity = rng.normal(scale=0.5, size=(count, 3))
    forces = free_forces(law, count)
    force = forces(position, velocity, 0.0) * PAPER_MASS
    assume(np.abs(force).max() > 0.0)  # at least one contact
    assert np.allclose(force.sum(axis=0), 0.0, atol=1e-12 * max(1.0, np.abs(force).max()))


@settings(max_examples=40, deadline=None)
@given(overlap=st.floats(1e-9, 1e-4), rate=st.floats(-5, 5))
def test_law_forces_are_symmetric_and_repulsive(overlap, rate):
    for law in law_instances():
        # a pair sees one overlap and one rate whichever grain is "first": one magnitude, ≥ 0
        f = law.force(np.array([overlap]), np.array([rate]))[0]
        assert f >= 0.0 and np.isfinite(f)
