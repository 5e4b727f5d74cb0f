"""A run, watched: a side view of the bed, frame by frame, as a video (.mp4) or animated GIF.

Each frame of the run file is one frame of the animation: the grains projected on the x–z plane
as circles of their true radius (the nearer ones, smaller y, drawn over the farther ones),
coloured by speed |v| on one scale for the whole animation, the cell's surfaces
(``Cell.surfaces``) seen edge-on along y — the base as a line at z_b (it moves), a lid as a line
at its height (moving with the base if it does), the cylinder's side wall as two lines at x = ±R,
a box's walls at x = ±Lx/2 as two lines (those at y = ±Ly/2 face the viewer and are not drawn),
the periodic box's outline as dashed lines — and the time and base phase written on it — the
paper's Fig. 5, moving. Lengths are in mm.

Matplotlib (Agg) draws the axes, labels, colour bar and fixed walls once; each frame redraws only
the grains and the surfaces moving with the base over that background (blitting), and Pillow
writes the time and phase on it (matplotlib's text layout alone takes 15-25 ms a frame on this
machine, Pillow's about 1.5 ms). That is some ten times faster than redrawing the figure, which is what matplotlib's
MovieWriters (FFMpegWriter, PillowWriter) do in ``grab_frame``. The frames go to ffmpeg
(H.264, CRF 20, .mp4) through the ``imageio-ffmpeg`` package, which ships an ffmpeg binary (extra
``viewers``), or to Pillow (.gif; no ffmpeg needed), which keeps every frame in memory until the
end (about 0.25 MB each: choose fewer frames with ``--frames`` for a long run).
"""
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402

from granflow.errors import InputError  # noqa: E402

HEIGHT_PIXELS = 720
"""Height of the animation (px); its width follows the bed's aspect (both multiples of 16, the
macro-block size of H.264)."""

DPI = 100
MARGINS = (60, 72, 48, 30, 14, 14)
"""Left, right, bottom, top margin, gap to the colour bar and its width, px."""
MM = 1e3
"""Lengths are drawn in mm."""

FORMATS = (".mp4", ".gif")

EDGE_ON = 1e-9
"""A face whose unit normal has a y component below this is seen edge-on (a line)."""
FIXED_STYLE = {"colors": "0.3", "linewidths": 1.5}
MOVING_STYLE = {"colors": "black", "linewidths": 3.0, "capstyle": "butt"}
OUTLINE_STYLE = {"colors": "0.45", "linewidths": 1.0, "linestyles": "dashed"}


class BedView:
    """The side view of the run ``run`` (a ``granflow.io.export.RunFrames``): a figure that
    ``draw(frame)`` sets to a frame. ``pixel(x, z)`` is where a point (m) lands in the image."""

    def __init__(self, run):
        self.scene, self.radius = run.scene, np.asarray(run.layout["radius"])
        (left, right), (bottom, top), fastest = _extent(run, self.radius)
        width, height = (right - left) * 1.15, (top - bottom) * 1.04
        centre = 0.5 * (left + right)
        size, view_box, bar_box = _layout(width / height)
        self.figure = plt.figure(figsize=size, dpi=DPI)
        axis = self.axis = self.figure.add_axes(view_box)
        axis.set(xlim=((centre - 0.5 * width) * MM, (centre + 0.5 * width) * MM),
                 ylim=(bottom * MM, (bottom + height) * MM), aspect="equal", xlabel="x (mm)", ylabel="z (mm)")
        self.moving = []  # (line collection, its segments at z_b = 0 in mm)
        for surface in self.scene.surfaces(bottom + height):  # open walls up to the top of the view
            segments = side_view(surface) * MM
            if not len(segments):
                continue
            style = OUTLINE_STYLE if surface.lines else MOVING_STYLE if surface.moves_with_base else FIXED_STYLE
            lines = axis.add_collection(LineCollection(segments, animated=surface.moves_with_base, **style))
            if surface.moves_with_base:
                self.moving.append((lines, segments))
        self.grains = EllipseCollection(2 * self.radius * MM, 2 * self.radius * MM, np.zeros(len(self.radius)),
                                        units="xy", offsets=np.zeros((len(self.radius), 2)),
                                        offset_transform=axis.transData, cmap="viridis", edgecolors="0.15",
                                        linewidths=0.4, animated=True)
        self.grains.set_clim(0.0, fastest or 1.0)
        axis.add_collection(self.grains)
        self.figure.colorbar(self.grains, cax=self.figure.add_axes(bar_box), label="speed |v| (m/s)")
        self.label, self.font, self.background = "", _font(), None
        driver = self.scene.driver
        axis.set_title(f"{len(self.radius)} grains" + (f", {driver.name} base, {1.0 / driver.period:g} Hz"
                                                       if driver is not None and math.isfinite(driver.period) else ""),
                       fontsize=10)

    def draw(self, frame):
        """Show ``frame`` (a RunFrames frame)."""
        position, t = np.asarray(frame["position"]), float(frame["time"])
        order = np.argsort(-position[:, 1], kind="stable")  # far (large y) first, near on top
        diameter = 2 * self.radius[order] * MM
        self.grains.set_widths(diameter)
        self.grains.set_heights(diameter)
        self.grains.set_offsets(position[order][:, [0, 2]] * MM)
        self.grains.set_array(np.linalg.norm(np.asarray(frame["velocity"])[order], axis=1))
        base = float(frame["base_position"]) * MM
        for lines, segments in self.moving:
            lines.set_segments(segments + np.array([0.0, base]))
        phase = self.scene.phase(t)
        self.label = (f"t = {t:.4f} s\nbase phase = " + ("n/a" if phase is None else f"{math.degrees(phase):5.1f}°")
                      + f"\nz_b = {base:.3f} mm")

    def pixel(self, x, z):
        """(column, row) of the image pixel at the point x, z (m), row 0 at the top."""
        self.axis.apply_aspect()
        column, up = self.axis.transData.transform((x * MM, z * MM))
        return int(column), int(self.figure.bbox.height - up)

    @property
    def size(self):
        """(width, height) of the image, px."""
        return int(self.figure.bbox.width), int(self.figure.bbox.height)

    def image(self):
        """The frame last drawn, as an (rows, columns, 4) RGBA array."""
        from PIL import Image, ImageDraw

        canvas = self.figure.canvas
        if self.background is None:
            canvas.draw()  # everything but the animated artists
            self.background = canvas.copy_from_bbox(self.figure.bbox)
        canvas.restore_region(self.background)
        for artist in (self.grains, *(lines for lines, _ in self.moving)):
            self.figure.draw_artist(artist)
        image = Image.fromarray(np.asarray(canvas.buffer_rgba()))
        left, top = self.pixel(self.axis.get_xlim()[0] / MM, self.axis.get_ylim()[1] / MM)  # the axes' corner
        ImageDraw.Draw(image).multiline_text((left + 8, top + 6), self.label, fill="black", font=self.font)
        return np.asarray(image)

    def close(self):
        plt.close(self.figure)


def animate(run, path, fps=30.0, progress=None):
    """Render every frame of ``run`` (a RunFrames) to ``path`` (.mp4 or .gif) at ``fps`` frames
    per second, updating ``progress`` (a tqdm bar, or None) per frame; returns the path."""
    path = output_path(path)
    view = BedView(run)
    encoder = (_gif if path.suffix.lower() == ".gif" else _mp4)(path, view.size, fps)
    try:
        next(encoder)
        for frame in run:
            view.draw(frame)
            encoder.send(view.image())
            if progress is not None:
                progress.update(1)
    finally:
        encoder.close()
        view.close()
    return path


def output_path(path):
    """``path`` as an animation file: InputError unless it ends in .mp4 or .gif and its folder exists."""
    target = Path(path)
    if target.suffix.lower() not in FORMATS:
        raise InputError(f"{path}: an animation is a {' or '.join(FORMATS)} file")
    if target.is_dir() or not target.parent.is_dir():
        raise InputError(f"{path}: {'is a folder' if target.is_dir() else f'the folder {target.parent} does not exist'}")
    return target


def _mp4(path, size, fps):
    """A generator that H.264-encodes the RGBA frames (arrays of ``size`` px) sent to it into
    ``path`` at ``fps``, until it is closed."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise InputError("an .mp4 animation needs imageio-ffmpeg: pip install 'granflow[viewers]' "
                         "(or write a .gif)") from None
    ffmpeg = imageio_ffmpeg.write_frames(str(path), size, pix_fmt_in="rgba", fps=fps, codec="libx264",
                                         quality=6, output_params=["-preset", "veryfast"])  # quality 6: CRF 20
    ffmpeg.send(None)
    try:
        while True:
            ffmpeg.send((yield).tobytes())
    except GeneratorExit:
        ffmpeg.close()


def _gif(path, size, fps):
    """A generator that collects the RGBA frames sent to it and, when it is closed, writes them
    to ``path`` as a looping GIF at ``fps`` (Pillow; 256 colours a frame)."""
    from PIL import Image

    frames = []
    try:
        while True:
            frames.append(Image.fromarray((yield)[..., :3]).quantize(method=Image.Quantize.FASTOCTREE,
                                                                    dither=Image.Dither.NONE))
    except GeneratorExit:
        frames[0].save(path, save_all=True, append_images=frames[1:], duration=1000.0 / fps, loop=0)


def _extent(run, radius):
    """((lowest x, highest x), (lowest z, highest z), highest speed) over every frame of ``run``:
    m, m, m/s — the grains' sides, bottoms and tops, the base, and the cell's box (its walls up to
    the grains' top in an open cell; none if the scene has no cell: the grains' alone)."""
    bottom, top, fastest = 0.0, 0.0, 0.0
    left, right = math.inf, -math.inf
    for frame in run:
        position, base = np.asarray(frame["position"]), float(frame["base_position"])
        x, z = position[:, 0], position[:, 2]
        bottom = min(bottom, base, float(np.min(z - radius, initial=base)))
        top = max(top, base, float(np.max(z + radius, initial=base)))
        left = min(left, float(np.min(x - radius, initial=0.0)))
        right = max(right, float(np.max(x + radius, initial=0.0)))
        fastest = max(fastest, float(np.max(np.linalg.norm(frame["velocity"], axis=1), initial=0.0)))
    bounds = run.scene.bounds(top)
    if bounds is not None:
        (left, _, low), (right, _, high) = bounds
        bottom, top = min(bottom, low), max(top, high)
    if not right > left:
        left, right = left - 1e-3, right + 1e-3
    return (left, right), (bottom, top), fastest


def side_view(surface):
    """The segments ((S, 2, 2): (x, z) ends, m) of ``surface`` (a ``granflow.cells.base.Surface``,
    at z_b = 0) seen along y: each face seen edge-on (its normal along x–z: a wall at constant
    x, a horizontal base or lid) as the segment it projects to, and the silhouette of a curved
    surface (the edges between faces turned towards and away from the viewer, e.g. a cylinder's
    sides at x = ±R); a wireframe's lines as they project (points dropped)."""
    vertices = surface.vertices
    segments = []
    if surface.lines:
        for line in surface.faces:
            segments += [(vertices[a][[0, 2]], vertices[b][[0, 2]]) for a, b in zip(line[:-1], line[1:])]
        return _distinct(segments)
    facing = {}
    for face in surface.faces:
        corners = vertices[list(face)]
        arms = corners - corners.mean(axis=0)
        normal = np.cross(arms, np.roll(arms, -1, axis=0)).sum(axis=0)  # twice the area vector (Newell)
        if not np.any(normal):
            continue
        side = normal[1] / np.linalg.norm(normal)
        if abs(side) < EDGE_ON:  # edge-on: the face projects to a segment
            projected = corners[:, [0, 2]]
            direction = projected[np.argmax(np.linalg.norm(projected - projected[0], axis=1))] - projected[0]
            along = projected @ direction
            segments.append((projected[np.argmin(along)], projected[np.argmax(along)]))
            continue
        for a, b in zip(face, (*face[1:], face[0])):
            facing.setdefault((min(a, b), max(a, b)), []).append(np.sign(side))
    segments += [(vertices[a][[0, 2]], vertices[b][[0, 2]]) for (a, b), sides in facing.items()
                 if len(sides) == 2 and sides[0] != sides[1]]
    return _distinct(segments)


def _distinct(segments):
    """``segments`` as an (S, 2, 2) array, each once (a wireframe's edges may project onto
    another's), those of zero length left out."""
    distinct = {tuple(sorted((tuple(map(float, a)), tuple(map(float, b))))) for a, b in segments}
    return np.array(sorted(ends for ends in distinct if ends[0] != ends[1]), dtype=float).reshape(-1, 2, 2)


def _font():
    """Matplotlib's monospace font (DejaVu Sans Mono) at 9 pt, for Pillow."""
    from matplotlib import font_manager
    from PIL import ImageFont

    return ImageFont.truetype(font_manager.findfont(font_manager.FontProperties(family="monospace")),
                              round(9 * DPI / 72))


def _layout(aspect):
    """(figure size in inches, view box, colour-bar box in figure fractions) for a view of
    width/height ``aspect``: HEIGHT_PIXELS high, the view as wide as its aspect wants, margins
    (``MARGINS``, px) for labels and the colour bar, the width a multiple of 16 px."""
    left, right, bottom, top, gap, bar = MARGINS
    view_height = HEIGHT_PIXELS - bottom - top
    view_width = max(view_height * aspect, 200.0)
    width = 16 * math.ceil((left + view_width + gap + bar + right) / 16)
    return ((width / DPI, HEIGHT_PIXELS / DPI),
            (left / width, bottom / HEIGHT_PIXELS, view_width / width, view_height / HEIGHT_PIXELS),
            ((left + view_width + gap) / width, bottom / HEIGHT_PIXELS, bar / width, view_height / HEIGHT_PIXELS))
