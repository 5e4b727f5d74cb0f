"""Output at scale: a run chooses the per-grain fields its frames write (``output.fields``) and how
often (``output.grain_every``), and may write a compressed, chunked netCDF-4 record
(``output.compression``): the values are those of the default netCDF-3 file bit for bit, xarray
opens it lazily, a killed compressed run resumes to the uninterrupted file, the viewers get the
frames that hold the grains, a viewer that needs a field the run left out says so on one line,
and bad ``output`` keys are one line naming the key."""
import netCDF4
import numpy as np
import pytest

from granflow.cli import main
from tests.conftest import CONFIGS
from tests.integration.test_edges import interrupted  # noqa: F401 (a fixture)
from tests.unit.test_config import cli_error

FRICTION = str(CONFIGS / "sheikh2015_friction.yaml")
GAS = str(CONFIGS / "granular_gas.yaml")
SHORT = ["--set", "run.settle=0", "--set", "run.duration=0.004", "--set", "output.checkpoint_interval=null"]
GRAIN_FRAMES = ("position", "velocity", "angular_velocity", "image")


def run(tmp_path, name, *overrides, config=FRICTION):
    path = tmp_path / f"{name}.nc"
    assert main(["run", config, "-o", str(path), *SHORT, *(item for o in overrides for item in ("--set", o))]) == 0
    return path


def per_grain(path):
    with netCDF4.Dataset(path) as ds:
        return {name: ds[name][:] for name in GRAIN_FRAMES if name in ds.variables}, ds.file_format


def test_a_run_writes_only_the_fields_it_names(tmp_path, capsys):
    whole, _ = per_grain(run(tmp_path, "whole"))
    path = run(tmp_path, "positions", "output.fields=[position]")
    chosen, _ = per_grain(path)
    assert set(whole) == {"position", "velocity", "angular_velocity"} and set(chosen) == {"position"}
    assert np.array_equal(chosen["position"], whole["position"])
    with netCDF4.Dataset(path) as ds:  # the frame's scalars stay
        assert {"base_work", "kinetic_energy", "time"} <= set(ds.variables) and len(ds["time"]) == 5
    capsys.readouterr()
    line = cli_error(capsys, "export", str(path), "-o", str(tmp_path / "bed.xyz"), "--format", "ovito")
    assert "no variable velocity (the run left it out: output.fields)" in line
    velocities = run(tmp_path, "velocities", "output.fields=[velocity]")
    capsys.readouterr()
    line = cli_error(capsys, "plot", "trajectories", str(velocities), "-o", str(tmp_path / "t.png"))
    assert "no variable position (the run left it out: output.fields)" in line


def test_positions_keep_their_image_counts_in_a_periodic_cell(tmp_path):
    chosen, _ = per_grain(run(tmp_path, "gas", "output.fields=[position]", "grains.count=100", config=GAS))
    assert set(chosen) == {"position", "image"}


def test_a_compressed_record_holds_the_same_values_and_opens_lazily(tmp_path):
    import xarray as xr

    plain, plain_format = per_grain(run(tmp_path, "plain"))
    path = run(tmp_path, "packed", "output.compression=4")
    packed, packed_format = per_grain(path)
    assert (plain_format, packed_format) == ("NETCDF3_64BIT_OFFSET", "NETCDF4")
    for name, values in plain.items():
        assert np.array_equal(packed[name], values), name
    with netCDF4.Dataset(path) as ds:
        filters = ds["position"].filters()
        assert filters["zlib"] and filters["shuffle"] and filters["complevel"] == 4
        assert ds["position"].chunking() == [1, len(ds.dimensions["grain"]), 3]
        assert ds["base_work"].filters()["zlib"] is False  # scalars per frame stay plain
    with xr.open_dataset(path) as ds:
        assert not ds["position"].variable._in_memory  # read when indexed, a frame at a time
        assert float(ds["position"][2, 0, 2]) == float(plain["position"][2, 0, 2])


def test_a_killed_compressed_run_resumes_to_the_whole_file(tmp_path, interrupted):  # noqa: F811
    args = ["--set", "run.settle=0", "--set", "run.duration=0.004", "--set", "output.checkpoint_interval=0.001",
            "--set", "grains.count=10", "--set", "output.compression=2"]
    assert main(["run", FRICTION, "-o", str(tmp_path / "whole.nc"), *args]) == 0
    interrupted(tmp_path / "cut.nc", *args, config=FRICTION)
    assert main(["run", FRICTION, "-o", str(tmp_path / "cut.nc"), *args, "--resume"]) == 0
    whole, _ = per_grain(tmp_path / "whole.nc")
    cut, _ = per_grain(tmp_path / "cut.nc")
    for name, values in whole.items():
        assert np.array_equal(cut[name], values), name


def test_the_grains_every_few_frames_and_the_scalars_every_frame(tmp_path, capsys):
    import xarray as xr

    plain, _ = per_grain(run(tmp_path, "plain"))
    path = run(tmp_path, "sparse", "output.compression=1", "output.grain_every=2",
               f"output.extra=[{{format: ovito, path: {tmp_path / 'live.xyz'}}}]")
    with netCDF4.Dataset(path) as ds:
        position = ds["position"][:]
        assert len(ds["time"]) == 5 and int(ds.grain_every) == 2 and len(ds["base_work"][:].compressed()) == 5
    assert np.array_equal(position[::2], plain["position"][::2]) and position[1::2].mask.all()
    with xr.open_dataset(path) as ds:
        assert np.isnan(ds["position"][1].values).all() and np.isfinite(ds["position"][2].values).all()
    capsys.readouterr()
    assert main(["export", str(path), "-o", str(tmp_path / "bed.xyz"), "--format", "ovito"]) == 0
    assert "3 frames" in capsys.readouterr().out  # frames 0, 2, 4: those that hold the grains
    live = (tmp_path / "live.xyz").read_text()
    assert live.count("Lattice=") == 3  # the viewer output written as the run went: the same frames


@pytest.mark.parametrize("override, start", [
    ("output.fields=[position, speed]", "output.fields.1: must be one of 'position', 'velocity', 'angular_velocity'"),
    ("output.fields=[position, position]", "output.fields.1: 'position' is listed twice"),
    ("output.fields=[]", "output.fields: must be a non-empty list"),
    ("output.compression=10", "output.compression: must be in [0, 9], got 10"),
    ("output.grain_every=3", "output.grain_every: 3 needs output.compression 1-9"),
])
def test_bad_output_keys_are_one_line(capsys, tmp_path, override, start):
    line = cli_error(capsys, "run", FRICTION, "-o", str(tmp_path / "bad.nc"), "--set", override)
    assert line.startswith(f"granflow: error: {start}"), line
