"""Long check (run with ``pytest --validation``): the paper's bed at 100 Hz gives the same heat
flux on ``run.backend: lammps`` as on granflow's compiled backend, within the two runs' errors
(3 standard errors in quadrature), frictionless and frictional (configs/sheikh2015_friction.yaml).
Both start from the same inserted bed; their trajectories part within a few collisions (the
codes take the contacts' velocities at different points of the step), so only the statistics
can agree. Measured (seed 1, 1 s after 0.2 s): see the test's printout.

    python3 -m pytest -q -p no:xdist --validation tests/validation/test_lammps_heat_flux.py -s
"""
import math

import pytest

from granflow.config import load_config
from granflow.simulation import Simulation
from tests.conftest import CONFIGS

pytest.importorskip("lammps")
pytest.importorskip("numba")


@pytest.mark.validation
@pytest.mark.parametrize("config", ["sheikh2015.yaml", "sheikh2015_friction.yaml"])
def test_lammps_and_granflow_give_the_same_heat_flux(tmp_path, config):
    fluxes = {}
    for backend in ("numba", "lammps"):
        overrides = [f"run.backend={backend}", "run.settle=0.2", "run.duration=1.0", "output.checkpoint_interval=null",
                     "diagnostics=[{type: heat_flux}]", f"output.path={tmp_path / backend}.nc"]
        summary = Simulation(load_config(CONFIGS / config, overrides)).run(progress=False)
        fluxes[backend] = summary["mean_heat_flux"], summary["mean_heat_flux_stderr"]
    (q_g, e_g), (q_l, e_l) = fluxes["numba"], fluxes["lammps"]
    print(f"\n{config}: granflow {q_g:.4g} ± {e_g:.2g}, LAMMPS {q_l:.4g} ± {e_l:.2g} W m-2 "
          f"({(q_l - q_g) / q_g:+.1%})")
    assert abs(q_l - q_g) < 3.0 * math.hypot(e_g, e_l)
