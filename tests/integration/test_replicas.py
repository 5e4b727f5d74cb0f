"""run.replicas: R independent beds in one state behave as R runs with seeds seed, seed+1, ...

Each replica must follow exactly the trajectory of the single run with its seed (its grains
meet only its own grains and sum their forces in the same order), and the summaries must hold
each replica's values, their mean and their spread."""
import numpy as np
import pytest
import xarray as xr

from granflow.simulation import Simulation

REPLICAS = 3
SEED = 2015


def lowered_bed(load_paper, backend, *overrides):
    """The paper's bed (every replica's column lowered onto the base, so contacts start at
    once), measured for a short window with every diagnostic."""
    config = load_paper(f"run.backend={backend}", "run.settle=0.002", "run.duration=0.006",
                        "output.interval=0.001", "grains.packing=0.35", "grains.initial_speed=1.0",
                        f"run.seed={SEED}", *overrides)
    simulation = Simulation(config)
    r = config.grains.species[0].radius
    for replica in simulation.replica_list:
        x = simulation.state.position[replica.grains]
        x[:, 2] -= x[:, 2].min() - r - simulation.driver.stroke / 2
    return simulation


@pytest.mark.parametrize("extra", [(), ("driver.rms_velocity=0.001", "grains.initial_speed=0.0")],
                         ids=["bouncing", "resting"])
def test_each_replica_is_the_run_with_its_seed(load_paper, tmp_path, backend, extra):
    """Also on a bed resting on a base too gentle to throw it, whose grains touch it at the end: each
    replica's diagnostics close their own grains' open episodes, and no other replica's."""
    if extra and backend == "numpy":
        pytest.skip("the close-out at the end is the diagnostics', the same on both backends: run on numba only")
    combined = lowered_bed(load_paper, backend, f"run.replicas={REPLICAS}", *extra)
    summary = combined.run(tmp_path / "replicas.nc", progress=False)
    singles = []
    for r in range(REPLICAS):
        single = lowered_bed(load_paper, backend, f"run.seed={SEED + r}", *extra)
        singles.append(single.run(tmp_path / f"single{r}.nc", progress=False))
        grains = combined.replica_list[r].grains
        assert np.array_equal(combined.state.position[grains], single.state.position)
        assert np.array_equal(combined.state.velocity[grains], single.state.velocity)
        assert combined.base_work[r] == pytest.approx(single.base_work[0], rel=1e-12)
    assert all(len(s["interaction_grain"]) > 0 and s["total_base_work"] != 0 for s in singles)
    for name in ("mean_heat_flux", "total_base_work", "energy_balance_residual", "fraction_type_I"):
        values = np.array([s[name] for s in singles])
        np.testing.assert_allclose(summary[f"{name}_per_replica"], values, rtol=1e-12)
        assert summary[name] == pytest.approx(values.mean(), rel=1e-12)
        assert summary[f"{name}_spread"] == pytest.approx(values.std(ddof=1), rel=1e-9)
    errors = np.array([s["mean_heat_flux_stderr"] for s in singles])
    assert summary["mean_heat_flux_stderr"] == pytest.approx(np.sqrt((errors**2).sum()) / REPLICAS, rel=1e-12)
    assert summary["mean_heat_flux_replica_stderr"] == pytest.approx(
        np.std([s["mean_heat_flux"] for s in singles], ddof=1) / np.sqrt(REPLICAS), rel=1e-9)
    np.testing.assert_array_equal(summary["interaction_grain"],
                                  np.concatenate([s["interaction_grain"] for s in singles]))
    np.testing.assert_array_equal(summary["interaction_replica"],
                                  np.repeat(np.arange(REPLICAS), [len(s["interaction_grain"]) for s in singles]))


def test_replica_file_layout(load_paper, tmp_path, backend):
    simulation = lowered_bed(load_paper, backend, "run.replicas=2")
    simulation.run(tmp_path / "r.nc", progress=False)
    with xr.open_dataset(tmp_path / "r.nc") as ds:
        assert ds["kinetic_energy"].dims == ("time", "replica") and ds.sizes["replica"] == 2
        assert ds.sizes["grain"] == 2 * simulation.config.grains.count
        assert list(np.unique(ds["grain_replica"])) == [0, 1]
        assert ds["mean_heat_flux_per_replica"].dims == ("replica",)
        assert int(ds["replicas"]) == 2
        per_replica = ds["base_work"].isel(time=-1).values
        np.testing.assert_allclose(per_replica, ds["total_base_work_per_replica"].values, rtol=1e-12)
