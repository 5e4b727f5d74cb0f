"""The vibrated bed from YAML: conservation laws, a drop test, drivers, insertion, reproducibility."""
import math

import numpy as np
import pytest

import granflow
from granflow.cli import main
from granflow.simulation import Simulation
from tests.conftest import CONFIGS

ELASTIC_FREE_GRAINS = ("contacts.grain_grain={type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}",
                       "run.gravity=0", "cell.side_wall=false", "cell.base=false", "grains.packing=0.35",
                       "grains.initial_speed=0.5", "run.settle=0", "diagnostics=[]")


def test_elastic_free_grains_conserve_energy_and_momentum(load_bed, tmp_path):
    simulation = Simulation(load_bed(*ELASTIC_FREE_GRAINS, "run.duration=0.004", "output.interval=4e-4"))
    momentum = simulation.state.momentum()
    energy = simulation.state.kinetic_energy()
    simulation.run(output=tmp_path / "free.nc")
    scale = float(np.sum(simulation.state.mass * np.linalg.norm(simulation.state.velocity, axis=1)))
    assert np.allclose(simulation.state.momentum(), momentum, atol=1e-12 * scale)
    final = simulation.state.kinetic_energy() + simulation.stepper.elastic_energy[0]
    assert final == pytest.approx(energy, rel=1e-4)
    import xarray as xr

    with xr.open_dataset(tmp_path / "free.nc") as ds:
        collisions_happened = float(ds.kinetic_energy.min()) < energy * (1 - 1e-4)
    assert collisions_happened  # energy went into the contacts on the way: grains did collide


def test_single_grain_bounces_with_calibrated_restitution(load_bed):
    config = load_bed("grains.count=1", "driver={type: static}", "run.settle=0")
    simulation = Simulation(config)
    g, r, gap = config.run.gravity, config.grains.species[0].radius, 1e-4
    simulation.state.position[0] = [0.0, 0.0, r + gap]
    simulation.state.velocity[0] = [0.0, 0.0, -math.sqrt(0.54**2 - 2 * g * gap)]  # meets the base at 0.54 m/s
    simulation.start_integrator()
    simulation.advance(round(2e-3 / simulation.dt))  # the contact lasts ~40 µs; then free flight
    z, w = simulation.state.position[0, 2] - r, simulation.state.velocity[0, 2]
    assert z > 0 and simulation.stepper.elastic_energy[0] == 0.0  # off the base again
    assert math.sqrt(w**2 + 2 * g * z) / 0.54 == pytest.approx(0.71, abs=2e-3)  # speed at separation


def test_sine_driver_rms_velocity_and_derivatives():
    driver = granflow.load_config(CONFIGS / "sheikh2015.yaml").driver
    t = np.linspace(0.0, 1.0 / driver.frequency, 20001)[:-1]
    z, u, a = driver.motion(t)
    assert np.sqrt(np.mean(u**2)) == pytest.approx(0.54, rel=1e-9)
    assert z.min() == pytest.approx(0.0, abs=1e-15) and z.max() == pytest.approx(driver.stroke)
    assert np.allclose(np.gradient(z, t), u, atol=1e-3 * u.max())
    assert np.allclose(np.gradient(u, t), a, atol=1e-3 * a.max())


def test_sine_amplitude_form_matches_rms_form(load_paper):
    driver = load_paper().driver
    other = load_paper(f"driver={{type: sine, frequency: 100, amplitude: {driver.a!r}}}").driver
    t = np.linspace(0, 0.05, 101)
    assert np.allclose(driver.motion(t), other.motion(t))


def test_tapping_driver_is_a_train_of_separated_smooth_taps(load_paper):
    driver = load_paper("driver={type: tapping, tap_duration: 0.01, interval: 0.05, peak_acceleration: 30}").driver
    t = np.linspace(0.0, 0.1, 200001)
    z, u, a = driver.motion(t)
    assert np.abs(a).max() == pytest.approx(30.0, rel=1e-3)
    assert np.allclose(np.gradient(z, t), u, atol=1e-3 * np.abs(u).max())
    between = (np.mod(t, 0.05) > 0.0101)
    assert np.all(z[between] == 0.0) and np.all(u[between] == 0.0)
    assert z.min() >= 0.0 and z.max() == pytest.approx(driver.stroke, rel=1e-6)


def test_tapping_shapes(load_paper):
    for shape in ("raised_cosine", "sine_fourth"):
        driver = load_paper(f"driver={{type: tapping, tap_duration: 0.01, interval: 0.02, amplitude: 1e-3, "
                            f"shape: {shape}}}").driver
        t = np.linspace(0.0, 0.01, 100001)[:-1]  # one tap (raised_cosine's acceleration jumps at its ends)
        z, u, a = driver.motion(t)
        assert np.abs(u).max() == pytest.approx(driver.peak_velocity, rel=1e-4)
        assert np.allclose(np.gradient(u, t)[1:-1], a[1:-1], atol=2e-3 * np.abs(a).max())


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_insertion_never_overlaps(load_paper, seed):
    simulation = Simulation(load_paper(f"run.seed={seed}", "grains.count=120", "cell.radius=0.02",
                                       "grains.packing=0.35"))
    x, r = simulation.state.position, simulation.config.grains.species[0].radius
    gaps = np.linalg.norm(x[:, None] - x[None], axis=2) + np.eye(len(x))
    assert gaps.min() >= 2 * r
    assert np.hypot(x[:, 0], x[:, 1]).max() <= simulation.config.cell.radius - r
    assert x[:, 2].min() >= simulation.driver.stroke + r


def test_insertion_fails_clearly_when_impossible(capsys, monkeypatch):
    import granflow.geometry

    monkeypatch.setattr(granflow.geometry, "_INSERTION_ATTEMPTS", 1)  # a dense column: one try fails
    code = main(["validate", str(CONFIGS / "sheikh2015.yaml")])  # validating alone inserts nothing
    assert code == 0
    capsys.readouterr()
    code = main(["run", str(CONFIGS / "sheikh2015.yaml"), "--set", "grains.count=200", "--set", "grains.packing=0.4"])
    err = capsys.readouterr().err
    assert code == 2 and "grains.packing" in err and err.count("\n") == 1


def test_same_seed_gives_identical_output(load_bed, tmp_path):
    import xarray as xr

    runs = []
    for name, seed in (("a", 7), ("b", 7), ("c", 8)):
        path = tmp_path / f"{name}.nc"
        granflow.run(load_bed(f"run.seed={seed}", "run.settle=0.003", "run.duration=0.005"), output=path)
        with xr.open_dataset(path) as ds:
            runs.append(ds.load())
    assert runs[0].identical(runs[1])
    assert not np.array_equal(runs[0].position.values, runs[2].position.values)


def test_cli_run_writes_cf_netcdf(tmp_path, capsys, backend):
    import xarray as xr
    import yaml

    out = tmp_path / "out.nc"
    assert main(["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(out), "--set", "run.duration=0.02",
                 "--set", "run.settle=0", "--set", f"run.backend={backend}"]) == 0
    assert "mean heat flux = " in capsys.readouterr().out
    with xr.open_dataset(out) as ds:
        for name, variable in ds.variables.items():
            assert "units" in variable.attrs and "long_name" in variable.attrs, name
        assert ds.position.dims == ("time", "grain", "xyz") and ds.sizes["grain"] == 40
        assert ds.time.size == 21 and ds.time.attrs["units"] == "s Since 1970-01-01"
        assert yaml.safe_load(ds.attrs["config"])["run"]["duration"] == 0.02
        assert ds.attrs["granflow_version"] == granflow.__version__ and ds.attrs["backend"] == backend
        assert math.isfinite(float(ds.mean_base_power_per_area)) and "mean_heat_flux_stderr" in ds
        assert ds.interaction_type.attrs["flag_meanings"] == "type_I type_II extended_type_II"


def test_base_work_is_exact_sum_of_force_times_velocity(load_bed, tmp_path):
    simulation = Simulation(load_bed("run.settle=0.03", "run.duration=0.01", "grains.count=10"))
    summary = simulation.run(output=tmp_path / "w.nc")
    assert summary["total_base_work"] > 0  # grains are on the base after settling; it does net work
    assert abs(summary["energy_balance_residual"]) < 0.02


def test_auto_time_step_and_warning(load_paper):
    from granflow.contact import hertz_contact_time
    from granflow.timestep import resolve_time_step

    config = load_paper()
    stiffest = hertz_contact_time(1.47e7, config.grains.species[0].mass / 2, 0.54)  # grain–grain is the shortest
    assert resolve_time_step(config) == pytest.approx(stiffest / 100)
    with pytest.warns(UserWarning, match="run.dt"):
        resolve_time_step(load_paper("run.dt=3e-6"))


def test_gear_runs_the_bed(load_bed, tmp_path):
    summary = granflow.run(load_bed("integrator={type: gear}", "run.settle=0.005", "run.duration=0.005"),
                           output=tmp_path / "g.nc")
    assert math.isfinite(summary["total_dissipated_energy"])


def test_numerical_guard_stops_run_and_keeps_file(tmp_path, capsys, backend):
    import xarray as xr

    out = tmp_path / "bad.nc"
    code = main(["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(out), "--set", "run.dt=2e-5",
                 "--set", "run.settle=0", "--set", "run.duration=0.5", "--set", f"run.backend={backend}"])
    err = capsys.readouterr().err
    assert code == 3 and "numerical guard" in err and "run.dt" in err
    with xr.open_dataset(out) as ds:
        assert ds.time.size >= 1
