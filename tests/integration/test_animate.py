"""granflow animate: frame count and image size of short animations (read back by Pillow and by
ffmpeg), a frame whose circles and base are where the run file says, and bad input."""
import sys

import matplotlib
import netCDF4
import numpy as np
import pytest

from granflow.analysis.animation import BedView
from granflow.cli import main
from granflow.io.export import RunFrames, parse_frames
from tests.conftest import CONFIGS

FRAMES = "0:6"


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("animate") / "run.nc"
    assert main(["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(path), "--set", "run.duration=0.01",
                 "--set", "run.settle=0"]) == 0
    return path


def view_of(path):
    with RunFrames(path, parse_frames(FRAMES)) as run:
        return BedView(run)


def test_gif_has_a_frame_per_run_frame_at_the_view_size(run_file, tmp_path):
    from PIL import Image

    assert main(["animate", str(run_file), "-o", str(tmp_path / "bed.gif"), "--frames", FRAMES, "--fps", "10"]) == 0
    view = view_of(run_file)
    with Image.open(tmp_path / "bed.gif") as gif:
        assert gif.n_frames == 6 and gif.size == view.size and gif.info["duration"] == 100
    assert view.size[1] == 720 and view.size[0] % 16 == 0


def test_mp4_has_a_frame_per_run_frame_at_the_view_size(run_file, tmp_path):
    ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="imageio-ffmpeg is not installed (pip install imageio-ffmpeg)")
    assert main(["animate", str(run_file), "-o", str(tmp_path / "bed.mp4"), "--frames", FRAMES, "--fps", "12"]) == 0
    assert ffmpeg.count_frames_and_secs(str(tmp_path / "bed.mp4")) == (6, 0.5)
    assert next(ffmpeg.read_frames(str(tmp_path / "bed.mp4")))["size"] == view_of(run_file).size


def test_each_circle_and_the_base_are_where_the_file_says(run_file, tmp_path):
    """Frame 4 of the GIF: the centre of a grain that no nearer grain hides has the colour of its
    speed, the ring just outside it is background, and the base line is at z_b."""
    from PIL import Image

    assert main(["animate", str(run_file), "-o", str(tmp_path / "bed.gif"), "--frames", FRAMES]) == 0
    with Image.open(tmp_path / "bed.gif") as gif:
        gif.seek(4)
        image = np.asarray(gif.convert("RGB")).astype(int)
    with netCDF4.Dataset(run_file) as ds:
        position, velocity = ds["position"][4], ds["velocity"][4]
        radius, base, cell = ds["grain_radius"][:], float(ds["base_position"][4]), 9e-3
        fastest = np.linalg.norm(ds["velocity"][0:6], axis=2).max()  # the colour scale of the animation
    view = view_of(run_file)
    x, z, r = position[:, 0], position[:, 2], radius
    apart = np.hypot(x[:, None] - x[None, :], z[:, None] - z[None, :])
    label_bottom = view.pixel(0.0, view.axis.get_ylim()[1] / 1e3)[1] + 60
    clear = [i for i in range(len(x)) if np.all(np.delete(apart[i], i) > r[i] + np.delete(r, i) + 0.5e-3)
             and abs(x[i]) + 1.2 * r[i] < cell and z[i] - 1.2 * r[i] > base and view.pixel(x[i], z[i] + 2 * r[i])[1]
             > label_bottom]
    assert clear, "every grain overlaps another, a wall, the base or the label in this view: choose another frame"
    colour = matplotlib.colormaps["viridis"](np.linalg.norm(velocity, axis=1) / fastest)[:, :3] * 255
    for i in clear:
        column, row = view.pixel(x[i], z[i])
        assert np.abs(image[row, column] - colour[i]).max() < 24, i
        for angle in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False):
            column, row = view.pixel(x[i] + 1.15 * r[i] * np.cos(angle), z[i] + 1.15 * r[i] * np.sin(angle))
            assert image[row, column].min() > 230, (i, angle)
    column, row = view.pixel(0.0, base)
    assert image[row, column].max() < 60


@pytest.mark.parametrize("argv, names", [
    (["RUN", "-o", "bed.avi"], "bed.avi: an animation is a .mp4 or .gif file"),
    (["RUN", "-o", "bed.gif", "--fps", "0"], "--fps: must be a positive number"),
    (["RUN", "-o", "bed.gif", "--frames", "3:99"], "--frames 3:99 is outside"),
    (["nowhere.nc", "-o", "bed.gif"], "nowhere.nc: no such file"),
])
def test_bad_input_is_one_line_and_exit_2(run_file, tmp_path, capsys, monkeypatch, argv, names):
    monkeypatch.chdir(tmp_path)
    assert main(["animate", *[str(run_file) if arg == "RUN" else arg for arg in argv]]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and names in err, err


def test_mp4_without_imageio_ffmpeg_says_what_to_install(run_file, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    assert main(["animate", str(run_file), "-o", str(tmp_path / "bed.mp4"), "--frames", "0:2"]) == 2
    assert "pip install 'granflow[viewers]'" in capsys.readouterr().err


LIDDED_BOX = "cell={type: box, size: [0.03, 0.025], lid: {height: 0.03, moves_with_base: true}}"


@pytest.fixture(scope="module")
def box_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("animate") / "box.nc"
    assert main(["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(path), "--set", "run.duration=0.002",
                 "--set", "run.settle=0", "--set", "output.interval=0.001", "--set", "diagnostics=[]",
                 "--set", "run.backend=numpy", "--set", LIDDED_BOX]) == 0  # (numba would compile for this cell)
    return path


def test_a_box_shows_its_side_walls_and_a_lid_moving_with_the_base(box_file):
    """The walls at x = ±15 mm are grey lines where no grain hides them, with background just
    outside; the walls at y = ±12.5 mm face the viewer and are not drawn; the base and the lid
    (30 mm above it) are black lines that move with z_b."""
    with RunFrames(box_file) as run:
        view = BedView(run)
        try:
            for k in (0, 2):
                frame = run.frame(k)
                view.draw(frame)
                image = view.image()[..., :3].astype(int)
                base = float(frame["base_position"])
                for z in (base, base + 0.03):
                    column, row = view.pixel(0.0, z)
                    assert image[row, column].max() < 60, (k, z)
                position, radius = np.asarray(frame["position"]), np.asarray(run.layout["radius"])
                for side in (-0.015, 0.015):
                    free = [z for z in np.linspace(base + 1e-3, base + 0.029, 40)
                            if np.all(np.hypot(position[:, 0] - side, position[:, 2] - z) > radius + 1e-3)]
                    assert free, "grains hide the wall everywhere: choose another frame"
                    for z in free:
                        column, row = view.pixel(side, z)
                        assert 50 < image[row, column].max() < 120 and np.ptp(image[row, column]) < 10, (side, z)
                        outside = view.pixel(side + np.sign(side) * 0.6e-3, z)[0]
                        assert image[row, outside].min() > 230, (side, z)
        finally:
            view.close()
    assert view.axis.get_ylim()[1] >= (0.03 + 2.0 * np.sqrt(2.0) * 0.54 / (2.0 * np.pi * 100.0)) * 1e3  # the lid's top


def segments(lines):
    """The segments of ``side_view`` as a sorted list of ((x, z), (x, z)) with sorted ends, mm."""
    return sorted(tuple(sorted(tuple(round(c * 1e3, 12) for c in end) for end in segment))
                  for segment in lines.tolist())


def test_the_side_view_of_a_surface_is_what_faces_the_viewer_edge_on():
    from granflow.analysis.animation import side_view
    from granflow.cells import Box, Cylinder

    wall, base = Cylinder(radius=0.009).surfaces(0.002, 0.05)
    assert segments(side_view(wall)) == [((-9.0, 0.0), (-9.0, 50.0)), ((9.0, 0.0), (9.0, 50.0))]  # its silhouette
    assert segments(side_view(base)) == [((-9.0, 0.0), (9.0, 0.0))]
    surfaces = {s.key: side_view(s) for s in Box(size=(0.03, 0.025), periodic=("x",)).surfaces(0.002, 0.05)}
    assert set(surfaces) == {"wall_y_low", "wall_y_high", "base", "periodic_box"}
    assert len(surfaces["wall_y_low"]) == len(surfaces["wall_y_high"]) == 0  # face on: not drawn
    assert segments(surfaces["periodic_box"]) == [((-15.0, 0.0), (-15.0, 50.0)), ((-15.0, 0.0), (15.0, 0.0)),
                                                  ((-15.0, 50.0), (15.0, 50.0)), ((15.0, 0.0), (15.0, 50.0))]
