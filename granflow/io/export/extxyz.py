"""The OVITO writer: a trajectory as one extended-XYZ file.

Of the three trajectory formats OVITO reads as one file — a LAMMPS text dump, AMBER-convention
netCDF and extended XYZ — extended XYZ is the one it reads most completely (checked with the
``ovito`` 3.17 Python module): named per-particle columns (``Properties=``) become OVITO's
Position, Velocity, Radius, Mass, Angular Velocity (``omega``), Particle Identifier (``id``) and
Particle Type with the species' names (``species``), and every ``key=value`` of a frame's
comment line becomes a global attribute of that frame: ``Time`` (s), ``Timestep``, and here
``base_position`` (m), ``base_velocity`` (m/s) and ``base_phase`` (rad), usable in OVITO's text
labels and Python modifiers. A LAMMPS dump gives the same particle columns and the time, but
drops any other per-frame value; OVITO's AMBER reader gives per-frame variables as attributes
but no species names, angular velocity only from a variable named as OVITO's property, and the
convention wants Å and ps.

Frames are appended as the run goes and flushed, so OVITO can open the file of a running or
killed run. Numbers are written exactly (shortest round-trip decimal). ``Lattice``/``Origin`` are
the cell's box (``Cell.bounds``: a cylinder's bounding box, a box's sides, up to the display
height of an open top or to a lid), fixed for the file, and ``pbc`` says which of its axes are
periodic: along those the box is the periodic box exactly, the positions are wrapped into it
and an ``image`` column (OVITO's Periodic Image) gives the periods taken off. A cell that
cannot be rebuilt, or has no box, gets no ``Lattice`` (OVITO then takes the grains' bounding
box). The format is a dozen lines of text, written here: ASE's extxyz writer, the reference
implementation, requires chemical-element species.
"""
import numpy as np

from granflow.io.export.viewer_writer import ViewerWriter


class ExtxyzWriter(ViewerWriter):
    """Extended XYZ for OVITO (``granflow export --format ovito``; ``ovito`` as an extra output)."""

    name = "ovito"
    extension = ".xyz"
    file = None

    def _create(self):
        self.file = open(self.path, "w", encoding="utf-8")
        self.cell = None

    def _write(self, frame):
        layout, scene = self.layout, self.scene
        if self.cell is None:  # the box of the first frame, kept: OVITO shows one cell throughout
            self.cell = _lattice(scene.bounds(scene.wall_height(frame["position"], layout["radius"])), scene.periods)
        columns = [("id", "I", 1, self.grain_ids)]
        if "species" in layout:
            columns.append(("species", "S", 1, layout["species"]))
        columns += [("pos", "R", 3, frame["position"]), ("velo", "R", 3, frame["velocity"]),
                    ("radius", "R", 1, layout["radius"]), ("mass", "R", 1, layout["mass"])]
        if "angular_velocity" in frame:
            columns.append(("omega", "R", 3, frame["angular_velocity"]))
        if "image" in frame:
            columns.append(("image", "I", 3, frame["image"]))
        if layout["replicas"] > 1:
            columns.append(("replica", "I", 1, layout["grain_replica"]))
        self.file.write(f"{layout['grains']}\n{self._comment(frame, columns)}\n")
        rows = zip(*(_text(values) for _, _, _, values in columns))
        self.file.write("".join(" ".join(row) + "\n" for row in rows))
        self.file.flush()

    def _comment(self, frame, columns):
        """The frame's comment line: cell, column layout, then its time and base as attributes."""
        t, scene = float(frame["time"]), self.scene
        fields = {"Time": repr(t), "Timestep": scene.step(t), "base_position": repr(float(frame["base_position"])),
                  "base_velocity": repr(float(frame["base_velocity"])), "base_phase": scene.phase(t),
                  "run_id": scene.run_id}
        properties = ":".join(f"{name}:{kind}:{width}" for name, kind, width, _ in columns)
        return " ".join([*([self.cell] if self.cell else []), f"Properties={properties}",
                         *(f"{key}={value}" for key, value in fields.items() if value is not None)])

    def close(self):
        if self.file is not None and not self.file.closed:
            self.file.close()


def _lattice(bounds, periods):
    """The header's ``Lattice``, ``Origin`` and ``pbc`` for the box ``bounds`` ((low, high)
    corners, m; None: no box, "") periodic along the axes of a nonzero period."""
    if bounds is None:
        return ""
    low, high = bounds
    a, b, c = (float(high[k]) - float(low[k]) for k in range(3))
    origin = " ".join(_number(x) for x in low)
    pbc = " ".join("T" if period else "F" for period in periods)
    return f'Lattice="{a!r} 0 0 0 {b!r} 0 0 0 {c!r}" Origin="{origin}" pbc="{pbc}"'


def _number(x):
    """``x`` written exactly, a zero as ``0``."""
    return "0" if x == 0 else repr(float(x))


def _text(values):
    """One text cell per grain (row): a vector's components joined by spaces, numbers exact."""
    values = np.asarray(values)
    if values.dtype == object or values.dtype.kind in "SU":
        return [str(value) for value in values]
    rows = values.reshape(len(values), -1).tolist()
    return [" ".join(map(repr, row)) for row in rows]
