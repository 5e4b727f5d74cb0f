"""The study's figures, drawn from tiny synthetic summary and run files."""
import argparse
import math

import netCDF4
import numpy as np
import pytest
import yaml

from granflow.analysis import plots, trajectories_plot
from granflow.analysis.sweep_summary import RUN_COLUMNS, write_summary
from granflow.cli import main as cli_main
from granflow.commands import plot as command
from granflow.diagnostics import CollisionTyping, HeatFlux
from granflow.errors import InputError
from granflow.io import NetcdfWriter
from granflow.variable import Column
from tests.conftest import CONFIGS

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

SMALL_STUDY = ["sweep.velocity_ratio={start: 0.5, stop: 1.0, num: 2}", "trajectories.velocity_ratios=[0.5]",
               "phase_map.velocity_ratio={start: 0.5, stop: 1.0, num: 2}", "phase_map.phases=2"]
"""Overrides that make configs/single_particle.yaml the smallest study (0.3 s)."""


def synthetic_summary(directory, frequencies=(15.0, 100.0, 1000.0, 20000.0), radius=2.3e-3, variants=None,
                      diagnostics=(HeatFlux, CollisionTyping)):
    """A sweep summary in ``directory`` with the columns of ``diagnostics``: a plateau of
    10 W m-2, 7 at 15 Hz, 0.5 at 20 kHz; one failed point, which the plots leave out."""
    directory.mkdir(parents=True, exist_ok=True)
    flux = {15.0: 7.0, 20000.0: 0.5}
    rows = [{"point": k, "name": f"point_{k:03d}", "variant": variant, "driver.frequency": f, "frequency": f,
             "grain_radius": radius, "mean_heat_flux": flux.get(f, 10.0), "mean_heat_flux_stderr": 0.3,
             "fraction_type_I": 0.7, "fraction_type_II": 0.2, "fraction_type_extended_II": 0.1, "status": "done"}
            for k, (variant, f) in enumerate((v, f) for v in (variants or [None]) for f in frequencies)]
    rows.append({"point": len(rows), "name": "failed", "frequency": 50.0, "grain_radius": radius, "status": "failed"})
    columns = [Column("point", "i4", "1", "index"), Column("name", "str", "1", "name"),
               *([Column("variant", "str", "1", "variant")] if variants else []),
               Column("driver.frequency", "f8", "Hz", "swept"), Column("frequency", "f8", "Hz", "frequency"),
               Column("grain_radius", "f8", "m", "radius"),
               *(column for diagnostic in diagnostics for column in diagnostic.summary_columns()), *RUN_COLUMNS,
               Column("status", "str", "1", "status")]
    return write_summary(rows, columns, directory, {"parameters": "driver.frequency"}, NetcdfWriter()).paths[0]


def synthetic_run(path, frequency=15.0, grains=4, frames=400, diagnostics=("heat_flux", "collision_typing")):
    """A run file with grains bouncing on a sine base and, with collision_typing among its
    ``diagnostics``, one interaction of each type (the third extended type II)."""
    time = np.linspace(0.0, 4.0 / frequency, frames)
    amplitude = math.sqrt(2) * 0.54 / (2 * math.pi * frequency)
    base = amplitude * (1 - np.sin(2 * math.pi * frequency * time))
    heights = base[:, None] + 2.3e-3 + np.abs(np.sin(np.outer(time, 40.0 + np.arange(grains)))) * 5e-3
    with netCDF4.Dataset(path, "w") as ds:
        ds.config = yaml.safe_dump({"driver": {"type": "sine", "frequency": frequency, "rms_velocity": 0.54},
                                    "diagnostics": [{"type": name} for name in diagnostics]})
        for name, size in (("time", frames), ("grain", grains), ("xyz", 3), ("interaction", 3)):
            ds.createDimension(name, size)
        ds.createVariable("time", "f8", ("time",))[:] = time
        ds.createVariable("base_position", "f8", ("time",))[:] = base
        ds.createVariable("grain_radius", "f8", ("grain",))[:] = 2.3e-3
        position = np.zeros((frames, grains, 3))
        position[:, :, 2] = heights
        ds.createVariable("position", "f8", ("time", "grain", "xyz"))[:] = position
        if "collision_typing" in diagnostics:
            for name, values in (("interaction_grain", [0, 1, 2]), ("interaction_start", [0.01, 0.05, 0.1]),
                                 ("interaction_contact_time", [4e-5, 1e-4, 0.02]), ("interaction_type", [1, 2, 3])):
                ds.createVariable(name, "f8", ("interaction",))[:] = values
    return path


def synthetic_profiles(path, scale):
    with netCDF4.Dataset(path, "w") as ds:
        ds.createDimension("height_bin", 5)
        ds.createVariable("profile_height", "f8", ("height_bin",))[:] = np.linspace(1e-3, 9e-3, 5)
        ds.createVariable("granular_temperature", "f8", ("height_bin",))[:] = scale * np.array(
            [1.0, 0.8, 0.6, 0.5, np.nan])


def assert_png(path):
    assert path.read_bytes()[:8] == PNG_MAGIC and path.stat().st_size > 10_000


def test_flux_figure_from_two_summaries(tmp_path):
    summaries = [synthetic_summary(tmp_path / "r230"), synthetic_summary(tmp_path / "r115", radius=1.15e-3)]
    assert_png(plots.plot_flux(summaries, tmp_path / "fig1.png"))


def test_plateau_and_done_rows(tmp_path):
    table, parameters = plots.read_summary(synthetic_summary(tmp_path))
    assert parameters == ["driver.frequency"] and "failed" not in table["name"]
    assert plots.plateau_flux(table["frequency"], table["mean_heat_flux"]) == 10.0


def test_trajectory_figure(tmp_path):
    synthetic_run(tmp_path / "run.nc")
    assert_png(trajectories_plot.plot_trajectories(tmp_path / "run.nc", tmp_path / "fig5.png", cycles=3))
    with pytest.raises(InputError, match="fewer than two frames"):
        trajectories_plot.plot_trajectories(tmp_path / "run.nc", tmp_path / "none.png", start=10.0)


def test_contact_law_figure(tmp_path):
    summary = synthetic_summary(tmp_path, frequencies=(100.0,), variants=["kuwabara_kono", "hertz", "linear"])
    for k, scale in enumerate((0.01, 0.1, 0.012)):
        synthetic_profiles(tmp_path / f"point_{k:03d}.nc", scale)
    assert_png(plots.plot_contact_laws(summary, tmp_path / "laws.png"))
    with pytest.raises(InputError, match="no variants"):
        plots.plot_contact_laws(synthetic_summary(tmp_path / "plain"), tmp_path / "none.png")


def synthetic_dissipation(path, energies, measurement_time=0.5, cell_radius=9.0e-3):
    """A point's run file with its measurement time, cell radius (in its config) and the
    dissipated energies ``energies`` ({(pair type, mechanism): J})."""
    with netCDF4.Dataset(path, "w") as ds:
        ds.config = yaml.safe_dump({"cell": {"radius": cell_radius}})
        ds.createVariable("measurement_time", "f8", ())[...] = measurement_time
        for (pair, mechanism), value in energies.items():
            ds.createVariable(plots.dissipation_name(pair, mechanism), "f8", ())[...] = value
    return path


MODEL_VARIANTS = {
    "frictionless": {("grain_grain", "normal"): 1e-5, ("grain_wall", "normal"): 2e-5, ("grain_base", "normal"): 8e-5},
    "linear_history": {("grain_grain", "normal"): 1e-5, ("grain_grain", "tangential"): 4e-6,
                       ("grain_wall", "normal"): 2e-5, ("grain_wall", "tangential"): 1e-5,
                       ("grain_base", "normal"): 7e-5, ("grain_base", "tangential"): 2e-5},
    "mindlin_rolling": {(pair, mechanism): 1e-5 for pair in plots.PAIR_LABELS for mechanism in plots.MECHANISMS},
    "old_run": None,  # no run file next to the summary: no dissipation split
}


def test_contact_model_figure(tmp_path, capsys):
    summary = synthetic_summary(tmp_path, frequencies=(100.0,), variants=list(MODEL_VARIANTS))
    for k, energies in enumerate(MODEL_VARIANTS.values()):
        if energies is not None:
            synthetic_dissipation(tmp_path / f"point_{k:03d}.nc", energies)
    table, _ = plots.read_summary(summary)
    rates = plots._dissipation_rates(summary, table, 1)
    assert set(rates) == set(MODEL_VARIANTS["linear_history"])
    assert rates["grain_base", "tangential"] == pytest.approx(2e-5 / (0.5 * math.pi * 9.0e-3 ** 2))
    assert plots._dissipation_rates(summary, table, 3) == {}
    assert_png(plots.plot_contact_models(summary, tmp_path / "models.png"))
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    assert command.main(parser.parse_args(["contact-models", str(summary), "-o", str(tmp_path / "cli")])) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path / 'cli.png'}\n"
    assert_png(tmp_path / "cli.png")


def test_contact_model_figure_needs_variants_and_a_dissipation_split(tmp_path):
    with pytest.raises(InputError, match="no variants"):
        plots.plot_contact_models(synthetic_summary(tmp_path / "plain"), tmp_path / "none.png")
    unsplit = synthetic_summary(tmp_path / "unsplit", frequencies=(100.0,), variants=["a", "b"])
    with pytest.raises(InputError, match=r"no dissipated_energy_grain_grain_normal .* run the sweep again"):
        plots.plot_contact_models(unsplit, tmp_path / "none.png")
    fluxless = synthetic_summary(tmp_path / "fluxless", (100.0,), variants=["a"], diagnostics=(CollisionTyping,))
    with pytest.raises(InputError, match=r"no mean_heat_flux \(a result of the heat_flux diagnostic"):
        plots.plot_contact_models(fluxless, tmp_path / "none.png")
    assert not (tmp_path / "none.png").exists()


def test_trajectories_without_collision_typing_draws_grains_and_base(tmp_path):
    run = synthetic_run(tmp_path / "run.nc", diagnostics=("heat_flux",))
    with pytest.warns(UserWarning, match="no collision_typing diagnostic, so its interactions are not marked"):
        assert_png(trajectories_plot.plot_trajectories(run, tmp_path / "fig5.png"))


def test_figures_name_the_diagnostic_a_summary_lacks(tmp_path):
    plain = synthetic_summary(tmp_path / "plain", diagnostics=(HeatFlux,), variants=["a", "b"])
    with pytest.raises(InputError, match=r"summary.nc: no fraction_type_I \(a result of the collision_typing "
                                         r"diagnostic: add \{type: collision_typing\}"):
        plots.plot_contact_laws(plain, tmp_path / "laws.png")
    untyped = synthetic_summary(tmp_path / "untyped", diagnostics=(CollisionTyping,))
    with pytest.raises(InputError, match=r"no mean_heat_flux \(a result of the heat_flux diagnostic"):
        plots.plot_flux([untyped], tmp_path / "fig1.png")


def test_plot_command(tmp_path, capsys):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    summary = synthetic_summary(tmp_path)
    assert command.main(parser.parse_args(["flux", str(summary), "-o", str(tmp_path / "fig1.png")])) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path / 'fig1.png'}\n"
    with pytest.raises(InputError, match="missing.nc: no such file"):
        command.main(parser.parse_args(["trajectories", str(tmp_path / "missing.nc"), "-o", "x.png"]))


def test_output_without_extension_is_written_and_reported_as_png(tmp_path, capsys):
    run = synthetic_run(tmp_path / "run.nc")
    assert cli_main(["plot", "trajectories", str(run), "-o", str(tmp_path / "fig")]) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path / 'fig.png'}\n"
    assert_png(tmp_path / "fig.png")
    assert not (tmp_path / "fig").exists()


@pytest.fixture(scope="module")
def single_particle_file(tmp_path_factory):
    """A ``granflow single-particle`` output of the shipped study made small."""
    path = tmp_path_factory.mktemp("single_particle") / "sp.nc"
    overrides = [argument for override in SMALL_STUDY for argument in ("--set", override)]
    assert cli_main(["single-particle", str(CONFIGS / "single_particle.yaml"), *overrides, "-o", str(path)]) == 0
    return path


def test_single_particle_figures(tmp_path, single_particle_file, capsys):
    capsys.readouterr()
    assert cli_main(["plot", "single-particle", str(single_particle_file), "-o", str(tmp_path / "figures")]) == 0
    written = [line.removeprefix("wrote ") for line in capsys.readouterr().out.splitlines()]
    assert sorted(written) == sorted(str(path) for path in (tmp_path / "figures").iterdir()) and len(written) == 4
    for path in written:
        assert_png(tmp_path / "figures" / path.rpartition("/")[2])


@pytest.mark.parametrize("case, words", [
    ("single_particle", "sp.nc: a single-particle analysis, not a run output (draw it with granflow plot "
                        "single-particle)"),
    ("summary", "summary.nc: a sweep summary, not a run output (draw it with granflow plot flux, contact-laws or "
                "contact-models)"),
    ("yaml", "single_particle.yaml: not a readable netCDF file"),
    ("no_folder", "nowhere/fig5.png: no such folder"),
])
def test_trajectories_of_the_wrong_input_is_one_line(tmp_path, single_particle_file, capsys, case, words):
    run = synthetic_run(tmp_path / "run.nc")
    inputs = {"single_particle": single_particle_file, "summary": synthetic_summary(tmp_path / "sweep"),
              "yaml": CONFIGS / "single_particle.yaml", "no_folder": run}
    output = tmp_path / ("nowhere" if case == "no_folder" else "") / "fig5.png"
    capsys.readouterr()
    assert cli_main(["plot", "trajectories", str(inputs[case]), "-o", str(output)]) == 2
    err = capsys.readouterr().err
    assert words in err and err.startswith("granflow: error: ") and err.count("\n") == 1
    assert not output.exists()


def test_single_particle_figures_of_a_run_is_one_line(tmp_path, capsys):
    run = synthetic_run(tmp_path / "run.nc")
    assert cli_main(["plot", "single-particle", str(run), "-o", str(tmp_path / "figures")]) == 2
    assert capsys.readouterr().err == (f"granflow: error: {run}: a run output, not a single-particle analysis "
                                       "(draw it with granflow plot trajectories)\n")


def test_trajectories_of_one_replica(tmp_path, capsys):
    """A run of two replicas (two grains each): replica 1's grains and interactions are drawn;
    a replica the file does not hold is one line."""
    run = synthetic_run(tmp_path / "run.nc")
    with netCDF4.Dataset(run, "a") as ds:
        ds.createVariable("grain_replica", "i4", ("grain",))[:] = [0, 0, 1, 1]
        ds.createVariable("interaction_replica", "i4", ("interaction",))[:] = [0, 1, 1]
        ds["interaction_grain"][:] = [0, 1, 1]  # within its replica
    assert cli_main(["plot", "trajectories", str(run), "-o", str(tmp_path / "r1.png"), "--replica", "1"]) == 0
    assert_png(tmp_path / "r1.png")
    assert cli_main(["plot", "trajectories", str(run), "-o", str(tmp_path / "r2.png"), "--replica", "2"]) == 2
    assert "--replica: " in capsys.readouterr().err and not (tmp_path / "r2.png").exists()
