"""granflow export, read back by the viewers' own libraries: OVITO's Python module (extended XYZ)
and VTK's XML reader (.vtp) with the .pvd time-series index; runs killed or still running, bad
input, replicas, and the writers as registered components."""
import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree

import netCDF4
import numpy as np
import pytest

from granflow.cli import main
from granflow.errors import InputError
from granflow.io.export import EXPORT_WRITERS, RunFrames, VtkWriter
from tests.conftest import CONFIGS

PAPER = str(CONFIGS / "sheikh2015.yaml")
SHORT = ["--set", "run.duration=0.01", "--set", "run.settle=0"]


def make_run(path, *extra):
    assert main(["run", PAPER, "-o", str(path), *SHORT, *extra]) == 0
    return path


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("export") / "run.nc")


@pytest.fixture(scope="module")
def replicated(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("export") / "replicas.nc", "--set", "run.replicas=2")


def frames_of(path):
    with netCDF4.Dataset(path) as ds:
        return {name: ds[name][:].filled(np.nan) for name in ("time", "position", "velocity", "base_position",
                                                               "grain_radius")}


def same(found, expected):
    """Equal to the last bit but one: the text is exact, OVITO's number parser may round the last."""
    np.testing.assert_allclose(np.asarray(found), expected, rtol=1e-15, atol=0)


def ovito_frames(path):
    io = pytest.importorskip("ovito.io", reason="OVITO's Python module is not installed (pip install ovito)")
    pipeline = io.import_file(str(path))
    return [pipeline.compute(k) for k in range(pipeline.source.num_frames)]


def vtk_reader():
    xml = pytest.importorskip("vtkmodules.vtkIOXML", reason="VTK is not installed (pip install vtk)")
    from vtkmodules.util.numpy_support import vtk_to_numpy

    def read(path):
        reader = xml.vtkXMLPolyDataReader()
        reader.SetFileName(str(path))
        reader.Update()
        data = reader.GetOutput()
        arrays = {name: vtk_to_numpy(data.GetPointData().GetArray(name)) for name in
                  (data.GetPointData().GetArrayName(i) for i in range(data.GetPointData().GetNumberOfArrays()))}
        arrays["points"] = vtk_to_numpy(data.GetPoints().GetData())
        return data, arrays
    return read


def collection(path):
    """[(time, part, file)] of a .pvd file, files resolved beside it."""
    return [(float(entry.get("timestep")), int(entry.get("part")), path.parent / entry.get("file"))
            for entry in ElementTree.parse(path).getroot().iter("DataSet")]


def test_ovito_reads_every_frame_with_radius_velocity_and_time(run_file, tmp_path):
    assert main(["export", str(run_file), "--format", "ovito", "-o", str(tmp_path / "bed")]) == 0
    data, expected = ovito_frames(tmp_path / "bed.xyz"), frames_of(run_file)
    assert len(data) == len(expected["time"]) == 11
    for k, frame in enumerate(data):
        particles = frame.particles
        assert particles.count == 40
        same(particles.positions[...], expected["position"][k])
        same(particles.velocities[...], expected["velocity"][k])
        assert np.allclose(particles["Radius"][...], expected["grain_radius"], rtol=1e-7, atol=0)  # OVITO: float32
        same(frame.attributes["Time"], expected["time"][k])
        same(frame.attributes["base_position"], expected["base_position"][k])


def with_species_and_rotation(source, target):
    """A copy of the run file ``source`` with grain species and angular velocities, as a run of
    two species of rotating grains would have; returns (species names, angular velocity)."""
    shutil.copy(source, target)
    with netCDF4.Dataset(target, "a") as ds:
        species = ds.createVariable("grain_species", "i4", ("grain",))
        species.flag_values, species.flag_meanings = np.array([1, 2], dtype="i4"), "glass steel"
        species[:] = 1 + np.arange(40) % 2
        omega = np.random.default_rng(1).normal(size=(len(ds.dimensions["time"]), 40, 3))
        ds.createVariable("angular_velocity", "f8", ("time", "grain", "xyz"))[:] = omega
    return np.where(np.arange(40) % 2, "steel", "glass"), omega


def test_ovito_gets_species_and_angular_velocity_where_the_run_has_them(run_file, tmp_path):
    species, omega = with_species_and_rotation(run_file, tmp_path / "rotating.nc")
    assert main(["export", str(tmp_path / "rotating.nc"), "--format", "ovito", "-o", str(tmp_path / "r.xyz")]) == 0
    frame = ovito_frames(tmp_path / "r.xyz")[4]
    types_ = frame.particles.particle_types
    assert [types_.type_by_id(code).name for code in types_[...]] == list(species)
    same(frame.particles["Angular Velocity"][...], omega[4])


def test_paraview_series_has_grains_and_the_moving_base(run_file, tmp_path):
    read = vtk_reader()
    assert main(["export", str(run_file), "--format", "vtk", "-o", str(tmp_path / "bed.pvd")]) == 0
    expected, grains, cell = frames_of(run_file), collection(tmp_path / "bed.pvd"), collection(tmp_path / "bed_cell.pvd")
    assert [t for t, _, _ in grains] == list(expected["time"])
    for k, (t, part, path) in enumerate(grains):
        data, arrays = read(path)
        assert part == 0 and data.GetNumberOfPoints() == data.GetNumberOfVerts() == 40
        assert np.array_equal(arrays["points"], expected["position"][k])
        assert np.array_equal(arrays["velocity"], expected["velocity"][k])
        assert np.array_equal(arrays["radius"], expected["grain_radius"])
        assert data.GetFieldData().GetArray("TimeValue").GetValue(0) == t
    assert [(t, part) for t, part, _ in cell] == [(t, part) for t in expected["time"] for part in (0, 1)]
    wall = read(cell[0][2])[0].GetBounds()
    assert np.allclose(wall[:4], [-9e-3, 9e-3, -9e-3, 9e-3], rtol=1e-6) and wall[4] == 0.0
    for k, (_, _, path) in enumerate(cell[1::2]):
        base = read(path)[0].GetBounds()
        assert base[4] == base[5] == expected["base_position"][k]


def test_paraview_gets_species_and_angular_velocity_where_the_run_has_them(run_file, tmp_path):
    read = vtk_reader()
    species, omega = with_species_and_rotation(run_file, tmp_path / "rotating.nc")
    assert main(["export", str(tmp_path / "rotating.nc"), "--format", "vtk", "-o", str(tmp_path / "r.pvd")]) == 0
    data, arrays = read(tmp_path / "r" / "grains_000004.vtp")
    names = data.GetFieldData().GetAbstractArray("species_names")
    assert [names.GetValue(int(code)) for code in arrays["species"]] == list(species)
    assert np.array_equal(arrays["angular_velocity"], omega[4])


def test_frames_and_replica_select_what_is_exported(replicated, tmp_path):
    assert main(["export", str(replicated), "--format", "ovito", "-o", str(tmp_path / "one.xyz"),
                 "--frames", "2:9:3", "--replica", "1"]) == 0
    expected, data = frames_of(replicated), ovito_frames(tmp_path / "one.xyz")
    same([frame.attributes["Time"] for frame in data], expected["time"][2:9:3])
    same(data[1].particles.positions[...], expected["position"][5, 40:])
    assert list(data[1].particles.identifiers[...]) == list(range(40, 80))
    assert main(["export", str(replicated), "--format", "ovito", "-o", str(tmp_path / "all.xyz")]) == 0
    every = ovito_frames(tmp_path / "all.xyz")[0].particles
    assert every.count == 80 and list(every["replica"][...]) == [0] * 40 + [1] * 40


def test_a_killed_run_exports_every_complete_frame(tmp_path):
    target = tmp_path / "killed.nc"
    process = subprocess.Popen([sys.executable, "-m", "granflow.cli", "run", PAPER, "-o", str(target),
                                "--set", "run.duration=2", "--set", "run.settle=0"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None and complete_frames(target) < 5:
        time.sleep(0.05)
    still_running = process.poll() is None
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert still_running, "the run ended before it could be killed"
    assert main(["export", str(target), "--format", "ovito", "-o", str(tmp_path / "killed.xyz")]) == 0
    expected = frames_of(target)
    assert len(ovito_frames(tmp_path / "killed.xyz")) == len(expected["time"]) >= 5


def complete_frames(path):
    """The complete frames of a run file that may not exist yet, or have none (0 then)."""
    try:
        with RunFrames(path) as run:  # the reading export does: also of a run still being written
            return run.count
    except InputError:
        return 0


def test_a_counted_but_unfilled_last_frame_is_left_out(run_file, tmp_path):
    shutil.copy(run_file, tmp_path / "partial.nc")
    with netCDF4.Dataset(tmp_path / "partial.nc", "a") as ds:
        ds["time"][11] = 0.011  # the record count grows; the frame's other values stay missing
    with RunFrames(tmp_path / "partial.nc") as run:
        assert run.count == 11


@pytest.mark.parametrize("argv, names", [
    (["nowhere.nc", "--format", "ovito"], "nowhere.nc: no such file"),
    (["RUN", "--format", "gsd"], "invalid choice: 'gsd'"),
    (["RUN", "--format", "ovito", "--frames", "5:20"], "--frames 5:20 is outside the file's 11 complete frames"),
    (["RUN", "--format", "ovito", "--frames", "11"], "outside the file's 11 complete frames"),
    (["RUN", "--format", "ovito", "--frames", "a:b"], "--frames 'a:b'"),
    (["RUN", "--format", "vtk", "--replica", "1"], "no replica 1 (the run has 1"),
])
def test_bad_input_is_one_line_and_exit_2(run_file, tmp_path, capsys, argv, names):
    argv = [str(run_file) if arg == "RUN" else arg for arg in argv]
    assert main(["export", *argv, "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("granflow: error: ") and names in err, err


def truncated(run_file, path):
    path.write_bytes(run_file.read_bytes()[:-3000])  # netCDF-C would read the missing records as zeros


def frames_missing(run_file, path):
    with netCDF4.Dataset(path, "w", format="NETCDF3_64BIT_OFFSET") as ds:
        ds.createDimension("time", None)
        ds.createVariable("base_position", "f8", ("time",))[:] = [0.0, 1e-3]  # the marker of a run file alone


@pytest.mark.parametrize("make, names", [(truncated, "shorter than its header says"),
                                         (frames_missing, "no variable time"),
                                         (lambda run, path: path.write_text("x\n"), "not a readable netCDF file"),
                                         (lambda run, path: path.mkdir(), "no such file")])
@pytest.mark.parametrize("command", [["export", "--format", "vtk", "-o", "out.pvd"], ["animate", "-o", "out.gif"]])
def test_a_file_that_is_not_a_whole_run_is_bad_input(run_file, tmp_path, capsys, monkeypatch, make, names, command):
    monkeypatch.chdir(tmp_path)
    make(run_file, tmp_path / "bad.nc")
    assert main([command[0], str(tmp_path / "bad.nc"), *command[1:]]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and names in err, err


@pytest.mark.parametrize("output, names", [("out.dump", "the ovito output is a .xyz file"),
                                           ("missing/out.xyz", "the folder")])
def test_an_output_it_cannot_write_is_bad_input(run_file, tmp_path, capsys, output, names):
    assert main(["export", str(run_file), "--format", "ovito", "-o", str(tmp_path / output)]) == 2
    assert names in capsys.readouterr().err


def test_the_writers_register_through_the_writer_hook(capsys):
    from granflow.registry import get_registry

    registry = get_registry()
    assert {name: registry.get("writer", name) for name in ("ovito", "vtk")} == {cls.name: cls for cls in EXPORT_WRITERS}
    assert all(cls.frames_only for cls in EXPORT_WRITERS)
    assert main(["plugins"]) == 0
    listed = capsys.readouterr().out
    assert "ovito" in listed and "vtk" in listed


def test_a_run_writes_its_viewer_outputs_as_it_goes(run_file, tmp_path):
    """output.extra: the same frames as a later export of the run file, frame for frame."""
    live = tmp_path / "live.nc"
    make_run(live, "--set", f"output.extra=[{{format: ovito, path: {tmp_path / 'live.xyz'}}}]")
    assert main(["export", str(live), "--format", "ovito", "-o", str(tmp_path / "later.xyz")]) == 0
    assert (tmp_path / "live.xyz").read_bytes() == (tmp_path / "later.xyz").read_bytes()
    assert len(ovito_frames(tmp_path / "live.xyz")) == len(frames_of(live)["time"])


def test_a_resumed_run_rebuilds_its_viewer_outputs(tmp_path, monkeypatch):
    import granflow.simulation

    extra = ["--set", f"output.extra=[{{format: ovito, path: {tmp_path / 'resumed.xyz'}}}]",
             "--set", "output.checkpoint_interval=0.004", "--set", "run.duration=0.012", "--set", "run.settle=0"]
    real = granflow.simulation.write_checkpoint

    def write_then_die(output, state):
        real(output, state)
        if state["accumulators"][4]:  # the first checkpoint of the measurement
            raise KeyboardInterrupt

    monkeypatch.setattr(granflow.simulation, "write_checkpoint", write_then_die)
    assert main(["run", PAPER, "-o", str(tmp_path / "resumed.nc"), *extra]) == 130
    monkeypatch.setattr(granflow.simulation, "write_checkpoint", real)
    assert main(["run", PAPER, "-o", str(tmp_path / "resumed.nc"), *extra, "--resume"]) == 0
    assert main(["export", str(tmp_path / "resumed.nc"), "--format", "ovito", "-o", str(tmp_path / "later.xyz")]) == 0
    assert (tmp_path / "resumed.xyz").read_bytes() == (tmp_path / "later.xyz").read_bytes()


@pytest.mark.parametrize("extra, names", [("[{format: netcdf, path: x.nc}]", "output.extra.0.format"),
                                          ("[{format: nope, path: x}]", "output.extra.0.format"),
                                          ("[{path: x}]", "output.extra.0.format"),
                                          ("{format: vtk}", "output.extra"),
                                          ("[{format: vtk, path: missing/x.pvd}]", "missing")])
def test_a_bad_viewer_output_is_one_line_naming_the_key(tmp_path, capsys, extra, names):
    assert main(["run", PAPER, "-o", str(tmp_path / "x.nc"), *SHORT, "--set", f"output.extra={extra}"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and names in err, err
    assert not (tmp_path / "x.nc").exists()  # refused before the run file is made


def test_a_viewer_format_is_not_a_record_format(tmp_path, capsys):
    assert main(["run", PAPER, "-o", str(tmp_path / "x.nc"), *SHORT, "--set", "output.format=vtk"]) == 2
    assert "output.format" in capsys.readouterr().err


def test_the_series_is_complete_after_each_frame_a_run_writes(run_file, tmp_path):
    vtk_reader()
    with RunFrames(run_file) as run:
        writer = VtkWriter()
        writer.open(tmp_path / "live.pvd", run.layout)
        for k, frame in enumerate(run):
            writer.write_frame(frame)  # as a run writes it: one frame at a time, the index valid after each
            assert len(collection(tmp_path / "live.pvd")) == k + 1
            assert len(collection(tmp_path / "live_cell.pvd")) == 2 * (k + 1)
        writer.close()


def test_vtk_without_the_vtk_package_says_what_to_install(run_file, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "vtkmodules.vtkIOXML", None)
    assert main(["export", str(run_file), "--format", "vtk", "-o", str(tmp_path / "bed.pvd")]) == 2
    assert "pip install 'granflow[viewers]'" in capsys.readouterr().err


# Cells other than the open cylinder: a box, a laterally periodic box under a fixed lid, a cylinder
# under a lid that moves with the base; each cell's surfaces (granflow.cells.Cell.surfaces).

CELL_RUN = ["--set", "run.duration=0.002", "--set", "run.settle=0", "--set", "output.interval=0.001",
            "--set", "diagnostics=[]", "--set", "run.backend=numpy"]
"""Three frames, from the numpy reference: a new set of walls would cost the compiled kernel a
compilation of minutes (its cache is per cell)."""
BOX = "{type: box, size: [0.03, 0.025]}"
PERIODIC_BOX = "{type: box, size: [0.03, 0.03], periodic: [x, y], lid: {height: 0.03}}"
LIDDED = "{radius: 9.0e-3, lid: {height: 0.03, moves_with_base: true}}"
STROKE = 2.0 * np.sqrt(2.0) * 0.54 / (2.0 * np.pi * 100.0)
"""The top of the paper's base's travel (m): twice the sine's amplitude √2 v_b / ω."""


def make_cell_run(path, cell, *extra):
    assert main(["run", PAPER, "-o", str(path), *CELL_RUN, "--set", f"cell={cell}", *extra]) == 0
    return path


@pytest.fixture(scope="module")
def box_run(tmp_path_factory):
    return make_cell_run(tmp_path_factory.mktemp("box") / "box.nc", BOX)


@pytest.fixture(scope="module")
def periodic_run(tmp_path_factory):
    return make_cell_run(tmp_path_factory.mktemp("periodic") / "periodic.nc", PERIODIC_BOX)


@pytest.fixture(scope="module")
def lidded_run(tmp_path_factory):
    return make_cell_run(tmp_path_factory.mktemp("lidded") / "lidded.nc", LIDDED, "--set", "grains.count=15")


def export_vtk(run, tmp_path):
    """Export ``run`` to ParaView; (frames of the run file, [(time, part, file)] of the cell series)."""
    assert main(["export", str(run), "--format", "vtk", "-o", str(tmp_path / "bed.pvd")]) == 0
    return frames_of(run), collection(tmp_path / "bed_cell.pvd")


def cell_parts(cell, frames):
    """The cell series' files, frame by frame: [[file of part 0, file of part 1, ...], ...]."""
    parts = {}
    for t, part, path in cell:
        parts.setdefault(t, {})[part] = path
    assert list(parts) == list(frames["time"])
    return [[files[part] for part in range(len(files))] for files in parts.values()]


def ovito_cell(path):
    """(cell matrix (3, 4): the three cell vectors then the origin, pbc flags) of frame 0 of an OVITO file."""
    frame = ovito_frames(path)[0]
    return np.asarray(frame.cell[...]), tuple(frame.cell.pbc)


def test_a_box_shows_its_four_walls_and_its_moving_base(box_run, tmp_path):
    read = vtk_reader()
    frames, cell = export_vtk(box_run, tmp_path)
    parts = cell_parts(cell, frames)
    assert [path.name for path in parts[0]] == ["wall_x_low.vtp", "wall_x_high.vtp", "wall_y_low.vtp",
                                                "wall_y_high.vtp", "base_000000.vtp"]
    assert all(files[:4] == parts[0][:4] for files in parts)  # the walls are written once
    walls = [read(path)[0] for path in parts[0][:4]]
    top = walls[0].GetBounds()[5]
    assert top > 0.0
    assert [wall.GetBounds() for wall in walls] == [(-0.015, -0.015, -0.0125, 0.0125, 0.0, top),
                                                    (0.015, 0.015, -0.0125, 0.0125, 0.0, top),
                                                    (-0.015, 0.015, -0.0125, -0.0125, 0.0, top),
                                                    (-0.015, 0.015, 0.0125, 0.0125, 0.0, top)]
    assert all(wall.GetNumberOfPolys() == 1 and wall.GetNumberOfPoints() == 4 for wall in walls)
    for k, files in enumerate(parts):
        base, arrays = read(files[4])
        z = frames["base_position"][k]
        assert base.GetBounds() == (-0.015, 0.015, -0.0125, 0.0125, z, z) and base.GetNumberOfPolys() == 1
    matrix, pbc = ovito_cell(export_ovito(box_run, tmp_path))
    assert pbc == (False, False, False)
    assert np.array_equal(matrix, [[0.03, 0, 0, -0.015], [0, 0.025, 0, -0.0125], [0, 0, top, 0]])  # as ParaView's walls


def export_ovito(run, tmp_path):
    assert main(["export", str(run), "--format", "ovito", "-o", str(tmp_path / "bed.xyz")]) == 0
    return tmp_path / "bed.xyz"


def test_ovito_knows_a_periodic_box_and_its_image_counts(periodic_run, tmp_path):
    shutil.copy(periodic_run, tmp_path / "crossing.nc")
    with netCDF4.Dataset(tmp_path / "crossing.nc", "a") as ds:  # as if grains had crossed faces
        ds["image"][:, :, :2] = np.random.default_rng(3).integers(-2, 3, size=ds["image"].shape[:2] + (2,))
        image = ds["image"][:]
    data, expected = ovito_frames(export_ovito(tmp_path / "crossing.nc", tmp_path)), frames_of(periodic_run)
    for k, frame in enumerate(data):
        assert tuple(frame.cell.pbc) == (True, True, False)
        assert np.array_equal(frame.cell[:, :2], [[0.03, 0.0], [0.0, 0.03], [0.0, 0.0]])  # the periods, exactly
        assert np.array_equal(frame.cell[:2, 3], [-0.015, -0.015]) and frame.cell[2, 3] == 0.0
        assert frame.cell[2, 2] == pytest.approx(STROKE + 0.03, rel=1e-12)  # up to the fixed lid
        same(frame.particles.positions[...], expected["position"][k])
        assert np.array_equal(frame.particles["image"][...], image[k])
        low = frame.cell[:, 3]
        inside = frame.particles.positions[:, :2] - low[:2]
        assert np.all((inside >= 0.0) & (inside < 0.03))


def test_paraview_shows_a_periodic_box_its_base_fixed_lid_and_outline(periodic_run, tmp_path):
    read = vtk_reader()
    frames, cell = export_vtk(periodic_run, tmp_path)
    parts = cell_parts(cell, frames)
    assert [path.name for path in parts[2]] == ["base_000002.vtp", "lid.vtp", "periodic_box.vtp"]
    lid, outline = read(parts[0][1])[0], read(parts[0][2])[0]
    height = STROKE + 0.03
    assert all(files[1:] == parts[0][1:] for files in parts)  # the fixed lid and the outline: written once
    assert lid.GetBounds()[:4] == (-0.015, 0.015, -0.015, 0.015)
    assert lid.GetBounds()[4] == lid.GetBounds()[5] == pytest.approx(height, rel=1e-12)
    assert outline.GetNumberOfLines() == 12 and outline.GetNumberOfPolys() == 0
    assert np.allclose(outline.GetBounds(), (-0.015, 0.015, -0.015, 0.015, 0.0, height), rtol=1e-12, atol=0)
    for k, files in enumerate(parts):
        base, arrays = read(files[0])
        assert base.GetBounds()[4] == base.GetBounds()[5] == frames["base_position"][k]
    _, grains = read(tmp_path / "bed" / "grains_000001.vtp")
    with netCDF4.Dataset(periodic_run) as ds:
        assert np.array_equal(grains["image"], ds["image"][1])


def test_a_lid_moving_with_the_base_is_drawn_where_it_is(lidded_run, tmp_path):
    read = vtk_reader()
    frames, cell = export_vtk(lidded_run, tmp_path)
    parts = cell_parts(cell, frames)
    assert [path.name for path in parts[1]] == ["side_wall.vtp", "base_000001.vtp", "lid_000001.vtp"]
    wall = read(parts[0][0])[0].GetBounds()
    assert wall[5] == pytest.approx(STROKE + 0.03, rel=1e-12)  # the side wall reaches the lid's highest position
    assert len({files[0] for files in parts}) == 1
    with netCDF4.Dataset(lidded_run) as ds:
        velocity = ds["base_velocity"][:]
    lids = []
    for k, files in enumerate(parts):
        lid, arrays = read(files[2])
        lids.append(lid.GetBounds()[4])
        assert lid.GetBounds()[4] == lid.GetBounds()[5] == 0.03 + frames["base_position"][k]
        assert np.allclose(lid.GetBounds()[:4], [-9e-3, 9e-3, -9e-3, 9e-3], rtol=1e-12)
        assert np.array_equal(arrays["velocity"][:, 2], np.full(lid.GetNumberOfPoints(), velocity[k]))
    assert len(set(lids)) == len(lids)  # it moved
    matrix, pbc = ovito_cell(export_ovito(lidded_run, tmp_path))
    assert pbc == (False, False, False) and matrix[2, 2] == wall[5]
    assert np.array_equal(matrix[:2], [[0.018, 0, 0, -0.009], [0, 0.018, 0, -0.009]])


def test_the_cylinder_header_is_its_bounding_box_up_to_twice_the_bed(run_file, tmp_path):
    """The open cylinder's OVITO cell, as before cells provided their surfaces: [−R, R]² × [0, h],
    h twice the top of the highest grain of the first frame, not periodic."""
    path = export_ovito(run_file, tmp_path)
    expected = frames_of(run_file)
    h = 2.0 * float(np.max(expected["position"][0, :, 2] + expected["grain_radius"]))
    header = path.read_text().splitlines()[1]
    assert header.startswith(f'Lattice="0.018 0 0 0 0.018 0 0 0 {h!r}" Origin="-0.009 -0.009 0" pbc="F F F" ')
    matrix, pbc = ovito_cell(path)
    assert pbc == (False, False, False) and np.array_equal(matrix, [[0.018, 0, 0, -0.009], [0, 0.018, 0, -0.009],
                                                                    [0, 0, h, 0]])


def with_cell(source, target, cell):
    """A copy of the run file ``source`` whose config's cell section is ``cell``."""
    import yaml

    shutil.copy(source, target)
    with netCDF4.Dataset(target, "a") as ds:
        config = yaml.safe_load(ds.config)
        config["cell"] = cell
        ds.config = yaml.safe_dump(config, sort_keys=False)
    return target


def test_a_cell_that_is_not_installed_leaves_the_grains_alone(run_file, tmp_path, capsys):
    read = vtk_reader()
    unknown = with_cell(run_file, tmp_path / "plugin.nc", {"type": "hexagonal_prism", "side": 0.01})
    data = ovito_frames(export_ovito(unknown, tmp_path))
    assert len(data) == 11 and data[0].particles.count == 40
    assert "Lattice=" not in (tmp_path / "bed.xyz").read_text().splitlines()[1]
    assert main(["export", str(unknown), "--format", "vtk", "-o", str(tmp_path / "bed.pvd")]) == 0
    assert not (tmp_path / "bed_cell.pvd").exists() and len(collection(tmp_path / "bed.pvd")) == 11
    assert read(tmp_path / "bed" / "grains_000003.vtp")[0].GetNumberOfPoints() == 40
    assert main(["animate", str(unknown), "-o", str(tmp_path / "bed.gif"), "--frames", "0:2"]) == 0


def test_a_later_export_of_another_cell_leaves_no_stale_frames(lidded_run, box_run, tmp_path):
    export_vtk(lidded_run, tmp_path)
    assert (tmp_path / "bed" / "lid_000002.vtp").exists()
    frames, cell = export_vtk(box_run, tmp_path)
    assert not list((tmp_path / "bed").glob("lid_*.vtp"))
    assert {path for _, _, path in cell} <= set((tmp_path / "bed").iterdir())


@pytest.mark.parametrize("cell", [BOX, PERIODIC_BOX, LIDDED, "{radius: 9.0e-3}", "{radius: 9.0e-3, side_wall: false}",
                                  "{type: box, size: [0.03, 0.03, 0.03], periodic: [x, y, z], base: false}",
                                  "{type: box, size: [0.03, 0.025], periodic: [y], lid: {height: 0.02, "
                                  "moves_with_base: true}}"])
def test_a_cell_shows_a_surface_for_each_wall_moving_as_it_does(cell):
    """Each wall of the cell (``walls``) has a surface of its name moving as it does, its mesh in
    the cell's box (``bounds``); a periodic box has its outline besides."""
    import yaml

    from granflow.config.fields import build_component

    built = build_component("cell", {"type": "cylinder", **yaml.safe_load(cell)}, "cell")  # (a type given wins)
    walls, surfaces = built.walls(STROKE), built.surfaces(STROKE, 0.05)
    assert ([(s.name, s.moves_with_base) for s in surfaces if not s.lines]
            == [(w.name, w.moves_with_base) for w in walls])
    assert [s.name for s in surfaces if s.lines] == (["the periodic box"] if built.periodic else [])
    low, high = built.bounds(STROKE, 0.05)
    for surface in surfaces:
        assert surface.faces and all(0 <= i < len(surface.vertices) for face in surface.faces for i in face)
        for z in (0.0, STROKE):
            vertices = surface.shifted(z)
            assert np.all(vertices >= np.array(low) - 1e-15) and np.all(vertices <= np.array(high) + 1e-15)


def test_a_periodic_run_writes_the_same_viewer_outputs_as_it_goes(tmp_path):
    """output.extra in a periodic box under a lid: frame for frame the files of a later export."""
    live = tmp_path / "live.nc"
    extra = (f"output.extra=[{{format: ovito, path: {tmp_path / 'live.xyz'}}}, "
             f"{{format: vtk, path: {tmp_path / 'live.pvd'}}}]")
    make_cell_run(live, PERIODIC_BOX, "--set", extra)
    assert main(["export", str(live), "--format", "ovito", "-o", str(tmp_path / "later.xyz")]) == 0
    assert (tmp_path / "live.xyz").read_bytes() == (tmp_path / "later.xyz").read_bytes()
    assert main(["export", str(live), "--format", "vtk", "-o", str(tmp_path / "later.pvd")]) == 0
    assert ([(t, part, path.name) for t, part, path in collection(tmp_path / "live_cell.pvd")]
            == [(t, part, path.name) for t, part, path in collection(tmp_path / "later_cell.pvd")])
    for name in ("grains_000002.vtp", "base_000002.vtp", "lid.vtp", "periodic_box.vtp"):
        assert (tmp_path / "live" / name).read_bytes() == (tmp_path / "later" / name).read_bytes(), name
