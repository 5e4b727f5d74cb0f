"""Long statistical check (run with ``pytest --validation``): the Brazil-nut intruder of
configs/brazil_nut.yaml rises, over independent replicas, with friction on every pair type.

The bed is the config's, shrunk to keep the check affordable: 200 small grains in an 11 mm cell (about seven layers), the same
intruder (radius ratio 3), dt = t_c / 20, 0.25 s of settling (the landing from the insertion
column, 0.12 m tall, reaches overlaps of 0.2 radii: run.max_overlap = 0.3) and 0.8 s (12 base periods)
measured, R = 8 replicas (1608 grains), on the default backend. Each replica's intruder is put on the base at the axis
before the run (the small grains lifted by one intruder diameter, so nothing overlaps), since
insertion places it at a random height. The claim: the mean rise h_final − h_start of the
intruder's centre over the replicas exceeds ``K`` standard errors of that mean (spread / √R)
and a fifth of the bed's small-grain depth; either fails for an intruder that stays put or sinks.
"""
import numpy as np
import pytest

from granflow.io.netcdf_reader import read_dataset
from granflow.simulation import Simulation

pytestmark = pytest.mark.validation
REPLICAS = 8
K = 3.0
"""Standard errors the mean rise must exceed."""
SHRUNK = [f"run.replicas={REPLICAS}", "run.settle=0.25", "run.duration=0.8", "run.dt=8.0e-6",
          "run.max_overlap=0.3", "grains.packing=0.4",
          "cell.radius=5.5e-3", "grains.species.0.count=200",
          "diagnostics=[{type: segregation, intruder: intruder}]"]


def intruder_on_the_base(simulation):
    """Put each replica's intruder (its last grain) on the base at the axis, at rest, and lift
    that replica's small grains by one intruder diameter (m)."""
    state, floor = simulation.state, simulation.driver.stroke
    for replica in simulation.replica_list:
        grains = np.arange(replica.grains.start, replica.grains.stop)
        intruder = grains[-1]
        radius = float(state.radius[intruder])
        state.position[grains[:-1], 2] += 2.0 * radius
        state.position[intruder] = (0.0, 0.0, floor + radius)
        state.velocity[intruder] = 0.0


def test_the_intruder_rises(tmp_path):
    from granflow.config import load_config
    from tests.conftest import CONFIGS

    simulation = Simulation(load_config(CONFIGS / "brazil_nut.yaml", SHRUNK))
    intruder_on_the_base(simulation)
    simulation.run(output=tmp_path / "brazil_nut.nc")
    _, results = read_dataset(tmp_path / "brazil_nut.nc", ("intruder_rise_per_replica", "species_height"))
    rise = np.asarray(results["intruder_rise_per_replica"].value, dtype=float)
    mean, stderr = rise.mean(), rise.std(ddof=1) / np.sqrt(len(rise))
    depth = np.asarray(results["species_height"].value)[0, 0] * 2.0  # the small grains' centre of mass: half-depth
    print(f"intruder rise per replica {np.round(rise * 1e3, 2)} mm: mean {mean * 1e3:.2f} ± {stderr * 1e3:.2f} mm "
          f"(bed depth ~{depth * 1e3:.1f} mm)")
    assert len(rise) == REPLICAS
    assert mean > K * stderr and mean > 0.2 * depth
