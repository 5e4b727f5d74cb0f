"""``run.backend: lammps``: the same config on LAMMPS' GRANULAR package. An elastic bed (where the
two codes' force laws are the same functions of the same state) follows the same trajectory, base
work and contact episodes as on granflow's reference backend in every built-in cell; a frictional
oblique impact differs only by the time discretisation of the velocity in the forces (first order
in dt); the base's phase; the run file; MPI ranks; and what LAMMPS cannot run, refused on one
line. The heat flux of the paper's bed against granflow's is in tests/validation."""
import importlib.util
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granflow.config import load_config
from granflow.simulation import Simulation
from tests.conftest import CONFIGS
from tests.unit.test_config import cli_error

pytest.importorskip("lammps")

ELASTIC = "{type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}"
IN_PHASE = "driver.phase=1.5707963267948966"
"""φ = π/2: granflow's base a (1 − sin(ωt + φ)) is LAMMPS' a (1 − cos ωt), with no step of lead."""
LAMMPS_RUN = ["output.checkpoint_interval=null", "diagnostics=[{type: heat_flux}, {type: profiles}]"]
CELLS = {
    "cylinder": "cell={radius: 9.0e-3}",
    "box": "cell={type: box, size: [0.02, 0.015]}",
    "periodic-box": "cell={type: box, size: [0.03, 0.03], periodic: [x, y]}",
    "fixed-lid": "cell={radius: 9.0e-3, lid: {height: 0.01}}",
    "moving-lid": "cell={radius: 9.0e-3, lid: {height: 0.012, moves_with_base: true}}",
}


def elastic_bed(backend, cell):
    """The r = 1.15 mm bed on ``backend`` in ``cell``, elastic Hertz contacts everywhere, lowered
    to 10 µm above the base (at its lowest at t = 0), grain 0 sent up into the lid (if any) and
    grain 1 across the periodic x face."""
    overrides = [f"run.backend={backend}", "run.settle=0", IN_PHASE, cell, "grains.initial_speed=0.5",
                 *(f"contacts.{pair}={ELASTIC}" for pair in ("grain_grain", "grain_wall", "grain_base", "grain_lid")),
                 *LAMMPS_RUN]
    s = Simulation(load_config(CONFIGS / "sheikh2015_r115.yaml", overrides))
    x, r = s.state.position, s.state.radius
    x[:, 2] -= (x[:, 2] - r).min() - 1.0e-5
    if s.config.cell.lid is not None:
        s.state.velocity[np.argmax(x[:, 2])] = [0.05, 0.0, 0.8]
    if s.config.cell.periodic:
        s.state.position[1, 0] = 0.015 - 1.0e-4
        s.state.velocity[1] = [0.7, 0.0, 0.0]
    return s


def episode_counts(simulation):
    """Each grain's ended grain–base episodes, drained from its log."""
    return np.bincount(simulation.base_log.drain()["grain"], minlength=simulation.state.count)


@pytest.mark.parametrize("cell", CELLS.values(), ids=CELLS.keys())
def test_an_elastic_bed_follows_granflows_trajectory(cell):
    runs = {}
    for backend in ("numpy", "lammps"):
        s = runs[backend] = elastic_bed(backend, cell)
        s.start_integrator()
        s.advance(3000)
        s.advance(3000)  # two LAMMPS runs: the second continues the first
    reference, lammps = runs["numpy"], runs["lammps"]
    for name in ("position", "velocity"):
        a, b = getattr(reference.state, name), getattr(lammps.state, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    assert reference.base_work[0] != 0.0
    assert lammps.base_work == pytest.approx(reference.base_work, rel=1e-9)
    assert lammps.lid_work == pytest.approx(reference.lid_work, rel=1e-9, abs=1e-18)
    if "moves_with_base: true" in cell:
        assert reference.lid_work[0] != 0.0
    counts = episode_counts(reference)
    assert counts.sum() > 0 and np.array_equal(episode_counts(lammps), counts)
    assert lammps.stepper.neighbour_builds > 1


def test_a_fully_periodic_elastic_gas_follows_granflows_trajectory():
    """configs/granular_gas.yaml (no base, walls or gravity; periodic in x, y and z) with an
    undamped linear law: LAMMPS' boundary p p p and hooke give granflow's trajectory."""
    law = "{type: linear, stiffness: 2.0e5, damping: 0.0, reference_velocity: 1.0}"
    runs = {}
    for backend in ("numpy", "lammps"):
        s = runs[backend] = Simulation(load_config(CONFIGS / "granular_gas.yaml", [
            f"run.backend={backend}", f"contacts.grain_grain={law}", "grains.count=200", *LAMMPS_RUN[:1],
            "diagnostics=[]"]))
        s.start_integrator()
        s.advance(3000)
    for name in ("position", "velocity"):
        a, b = getattr(runs["numpy"].state, name), getattr(runs["lammps"].state, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    assert runs["lammps"].stepper.neighbour_builds > 1


def oblique_impact(backend, dt):
    """A grain meeting the static base at 0.5 m/s with 0.3 m/s along x and 0.1 along y (viscoelastic
    Hertz, linear_history friction), stepped until it has left: velocity and spin."""
    law = ("{type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.7, reference_velocity: 0.54,"
           " tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}")
    s = Simulation(load_config(CONFIGS / "sheikh2015.yaml", [
        f"run.backend={backend}", "run.settle=0", "grains.count=1", "driver={type: static}", "run.gravity=0",
        "cell.side_wall=false", f"contacts.grain_base={law}", f"contacts.grain_grain={law}", f"run.dt={dt}",
        *LAMMPS_RUN]))
    s.state.position[0] = [0.0, 0.0, 2.3e-3 + 1e-6]
    s.state.velocity[0] = [0.3, 0.1, -0.5]
    s.start_integrator()
    s.advance(round(9.0e-5 / dt))  # the contact lasts 55 µs
    assert s.state.position[0, 2] > 2.3e-3 + 1e-6
    return s.state.velocity[0].copy(), s.state.angular_velocity[0].copy()


def test_a_frictional_impact_differs_only_by_the_time_step():
    """granflow evaluates a contact's damping and spring increment at the predicted end-of-step
    velocity, LAMMPS at the half-step one: the outcomes differ at first order in dt."""
    differences = []
    for dt in (3.0e-8, 3.0e-9):
        (v_g, w_g), (v_l, w_l) = oblique_impact("numpy", dt), oblique_impact("lammps", dt)
        assert w_g[1] > 100.0 and v_g[2] > 0.3  # it spun up and rebounded
        differences.append((np.abs(v_l - v_g).max() / np.abs(v_g).max(), np.abs(w_l - w_g).max() / np.abs(w_g).max()))
    (velocity, spin), (finer_velocity, finer_spin) = differences
    assert velocity < 1e-3 and spin < 1e-3
    assert 5.0 < velocity / finer_velocity < 20.0 and 5.0 < spin / finer_spin < 20.0


def test_the_base_leads_by_less_than_half_a_step(load_paper):
    s = Simulation(load_paper("run.backend=lammps", *LAMMPS_RUN))
    t = s.stepper.translation
    lead = t.shift_steps * s.dt - (3.0 * math.pi / 2.0) / s.driver.omega  # φ = 0: LAMMPS runs 3T/4 ahead
    assert abs(t.base_lead) <= 0.5 * s.dt and t.base_lead == pytest.approx(lead, abs=1e-18)


def run_file(tmp_path, name, launcher=(), overrides=("run.duration=0.02", "run.settle=0.01")):
    """``granflow run`` of the paper's bed on LAMMPS (by default for 20 ms after 10 ms), through
    ``launcher``."""
    path = tmp_path / f"{name}.nc"
    command = [*launcher, sys.executable, "-m", "granflow.cli", "run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(path),
               "--set", "run.backend=lammps", *(item for override in (*LAMMPS_RUN, *overrides) for item in ("--set", override))]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return path, done.stdout


def test_a_run_on_lammps_writes_granflows_run_file(tmp_path):
    import xarray as xr

    path, report = run_file(tmp_path, "one")
    assert "(lammps)" in report and "energy balance residual = n/a" in report
    with xr.open_dataset(path) as ds:
        assert ds.attrs["backend"] == "lammps" and ds.attrs["lammps_ranks"] == 1
        assert "fix wall1 all wall/gran granular hertz" in ds.attrs["lammps_commands"]
        assert ds.sizes["time"] == 21 and np.isfinite(ds["position"].values).all()
        assert float(ds["mean_heat_flux"]) > 0.0 and int(ds["grain_base_collisions"]) > 0
        assert np.isnan(float(ds["energy_balance_residual"]))
        assert "number_density" in ds or any("profile" in name for name in ds.data_vars)


def mpirun():
    """The mpirun of this environment (the mpich wheel's, beside the interpreter) or of PATH; the
    test is skipped without it or mpi4py."""
    beside = Path(sys.executable).parent / "mpirun"
    found = str(beside) if beside.exists() else shutil.which("mpirun")
    if found is None or importlib.util.find_spec("mpi4py") is None:
        pytest.skip("no mpirun or mpi4py")
    return found


def test_two_mpi_ranks_run_the_bed_as_one(tmp_path):
    import xarray as xr

    one, _ = run_file(tmp_path, "one")
    two, report = run_file(tmp_path, "two", (mpirun(), "-n", "2"))
    assert report.count("wrote ") == 1  # rank 0 reports and writes
    with xr.open_dataset(one) as a, xr.open_dataset(two) as b:
        assert b.attrs["lammps_ranks"] == 2
        for name in ("position", "velocity", "base_work"):
            assert np.array_equal(a[name].values, b[name].values), name


@pytest.mark.parametrize("override, start", [
    ("run.replicas=2", "run.replicas: 2 replicas: run.backend lammps runs one bed"),
    ("integrator={type: gear}", "integrator.type: 'gear': run.backend lammps integrates by velocity Verlet"),
    ("driver={type: tapping, amplitude: 1.0e-3, tap_duration: 1.0e-3, interval: 0.01}",
     "driver.type: 'tapping' has no LAMMPS counterpart"),
    ("diagnostics=[{type: collision_typing}]", "diagnostics.0: collision_typing needs each grain-base contact"),
    ("output.checkpoint_interval=0.1", "output.checkpoint_interval: run.backend lammps does not checkpoint"),
    ("grains={species: [{name: a, count: 20, radius: 2.3e-3, mass: 6.74e-6}, {name: b, count: 20, radius: 2.0e-3, "
     "mass: 6.74e-6}]}", "grains: 2 species: run.backend lammps runs beds of one species"),
    ("contacts.grain_base.tangential={type: linear_history, stiffness: 1.0e4, damping: 0.1, friction: 0.3}",
     "contacts.grain_base.tangential.damping: 0.1 N s/m: LAMMPS scales the tangential damping"),
])
def test_what_lammps_cannot_run_is_one_line(capsys, tmp_path, override, start):
    overrides = ["run.backend=lammps", "output.checkpoint_interval=null", "diagnostics=[{type: heat_flux}]", override]
    argv = ["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(tmp_path / "bad.nc")]
    line = cli_error(capsys, *argv, *(item for item in overrides for item in ("--set", item)))
    assert line.startswith(f"granflow: error: {start}"), line
    assert not (tmp_path / "bad.nc").exists()


def test_two_mpi_ranks_run_a_bed_of_ten_thousand_grains(tmp_path):
    import xarray as xr

    path, report = run_file(tmp_path, "large", (mpirun(), "-n", "2"), (
        "grains.count=10000", "cell.radius=0.142", "run.settle=0", "output.interval=1.0e-4", "run.duration=2.0e-4"))
    assert report.count("wrote ") == 1
    with xr.open_dataset(path) as ds:
        assert ds.attrs["lammps_ranks"] == 2 and ds.sizes["grain"] == 10000 and ds.sizes["time"] == 3
        assert np.isfinite(ds["position"].values).all() and (ds["position"][-1, :, 2] > 0.0).all()


def test_a_step_too_long_for_lammps_stops_the_run_on_one_line_and_keeps_its_frames(tmp_path, capsys):
    from granflow.cli import main

    path = tmp_path / "lost.nc"
    code = main(["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(path), "--set", "run.backend=lammps",
                 *(item for override in (*LAMMPS_RUN, "run.settle=0", "run.duration=0.01", "run.dt=2e-5",
                                         "output.interval=0.001") for item in ("--set", override))])
    errors = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("granflow: warning")]
    assert code == 3 and len(errors) == 1 and "LAMMPS stopped within the next" in errors[0], errors
    assert "Lost atoms" in errors[0] and "reduce run.dt" in errors[0]
    with __import__("netCDF4").Dataset(path) as ds:
        assert len(ds["time"]) >= 2  # the frames written before it stopped
