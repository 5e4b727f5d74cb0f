"""The ParaView writer: a run as VTK XML PolyData files (.vtp) and two time-series indices (.pvd).

``-o bed.pvd`` writes, for each frame k, ``bed/grains_<k>.vtp``: the grains as points (a vertex
each) with point data ``radius`` (m), ``mass`` (kg), ``velocity`` (m/s), ``speed`` (m/s),
``grain`` (number in the run file), and where the run has them ``angular_velocity`` (rad/s),
``replica``, ``image`` (the periodic image counts of a periodic cell, whose positions are
wrapped into its box) and ``species`` (an index into the field data ``species_names``); field
data ``TimeValue`` (s, ParaView's time of a lone file), ``base_position`` (m), ``base_velocity``
(m/s) and ``base_phase`` (rad, NaN without a period). ``bed.pvd`` indexes them with the frame
times. The cell goes to ``bed_cell.pvd``: a part per surface of the cell (``Cell.surfaces``, in its
order, open walls up to the display height of ``granflow.io.export.scene``), a surface that
moves with the base (the base, a lid moving with it) written in each frame at z_b
(``bed/<key>_<k>.vtp``, with point data ``velocity``), a fixed one once (``bed/<key>.vtp``): for
the cylinder part 0 the side wall (``side_wall.vtp``), part 1 the base (``base_<k>.vtp``), part 2
the lid; for a box its walls, base and lid, and in a periodic box the outline of the periodic box
(lines). A cell without surfaces (or one that cannot be rebuilt) has no ``bed_cell.pvd``. Grains
and cell are separate series so that ParaView's Glyph or Point Gaussian filter (scale by
``radius``; a Glyph sphere of radius 0.5 needs a scale factor of 2) applies to the grains alone.

The .vtp files are written by VTK's own ``vtkXMLPolyDataWriter`` (the ``vtk`` package, extra
``viewers``; binary, appended), the meshes those of the cell's surfaces; the .pvd index is
``granflow.io.export.pvd``.
"""
import math
import re

import numpy as np

from granflow.errors import InputError
from granflow.io.export.pvd import PvdIndex
from granflow.io.export.viewer_writer import ViewerWriter

FRAME_FILE = re.compile(r".+_[0-9]{6}\.vtp")
"""A file of one frame (``grains_<k>.vtp``, ``<surface key>_<k>.vtp``) of an earlier output."""


class VtkWriter(ViewerWriter):
    """VTK XML for ParaView (``granflow export --format vtk``; ``vtk`` as an extra output)."""

    name = "vtk"
    extension = ".pvd"
    indices = ()

    def _create(self):
        self.vtk = _vtk()
        self.folder = self.path.with_suffix("")
        self.folder.mkdir(exist_ok=True)
        for stale in self.folder.glob("*_*.vtp"):
            if FRAME_FILE.fullmatch(stale.name):
                stale.unlink()  # frames of an earlier, longer output
        self.grains_index = PvdIndex(self.path)
        self.cell_index, self.surfaces, self.fixed = None, None, {}
        self.indices = (self.grains_index,)
        self.writer = self.vtk.vtkXMLPolyDataWriter()
        self.writer.SetDataModeToAppended()
        self.writer.EncodeAppendedDataOff()

    def _write(self, frame):
        k, t, scene = self.frames, float(frame["time"]), self.scene
        grains = self.folder / f"grains_{k:06d}.vtp"
        self._save(self._grains(frame), grains)
        self.grains_index.add(t, [grains])
        if self.surfaces is None:  # the first frame sets the display height of open walls
            self.surfaces = scene.surfaces(scene.wall_height(frame["position"], self.layout["radius"]))
            self.keys = _file_keys(self.surfaces)
            if self.surfaces:
                self.cell_index = PvdIndex(self.path.with_name(f"{self.path.stem}_cell.pvd"))
                self.indices = (self.grains_index, self.cell_index)
        if self.cell_index is None:
            return
        parts = []
        for surface, key in zip(self.surfaces, self.keys):
            if surface.moves_with_base:
                parts.append(self.folder / f"{key}_{k:06d}.vtp")
                self._save(self._surface(surface, frame), parts[-1])
            else:
                if key not in self.fixed:
                    self.fixed[key] = self.folder / f"{key}.vtp"
                    self._save(self._surface(surface, frame), self.fixed[key])
                parts.append(self.fixed[key])
        self.cell_index.add(t, parts)

    def _grains(self, frame):
        """The grains of ``frame`` as vtkPolyData: a vertex per grain, with their fields."""
        vtk, layout, t = self.vtk, self.layout, float(frame["time"])
        n = layout["grains"]
        polydata = vtk.vtkPolyData()
        points = vtk.vtkPoints()
        points.SetData(self._array("position", frame["position"]))
        polydata.SetPoints(points)
        vertices = vtk.vtkCellArray()
        vertices.SetData(vtk.numpy_to_vtkIdTypeArray(np.arange(n + 1), deep=True),
                         vtk.numpy_to_vtkIdTypeArray(np.arange(n), deep=True))
        polydata.SetVerts(vertices)
        velocity = np.asarray(frame["velocity"])
        fields = {"radius": layout["radius"], "mass": layout["mass"], "velocity": velocity,
                  "speed": np.linalg.norm(velocity, axis=1), "grain": self.grain_ids}
        if "angular_velocity" in frame:
            fields["angular_velocity"] = frame["angular_velocity"]
        if "image" in frame:
            fields["image"] = frame["image"]
        if layout["replicas"] > 1:
            fields["replica"] = layout["grain_replica"]
        if "species" in layout:
            names, fields["species"] = np.unique(layout["species"].astype(str), return_inverse=True)
            polydata.GetFieldData().AddArray(self._names("species_names", names))
        for name, values in fields.items():
            polydata.GetPointData().AddArray(self._array(name, values))
        phase = self.scene.phase(t)
        for name, value in (("TimeValue", t), ("base_position", frame["base_position"]),
                            ("base_velocity", frame["base_velocity"]),
                            ("base_phase", math.nan if phase is None else phase)):
            polydata.GetFieldData().AddArray(self._array(name, [float(value)]))
        return polydata

    def _surface(self, surface, frame):
        """``surface`` (a ``granflow.cells.base.Surface``) as vtkPolyData: its polygons (or lines) at
        the base position of ``frame``; one that moves with the base has point data ``velocity``
        (0, 0, u_b)."""
        vtk = self.vtk
        polydata = vtk.vtkPolyData()
        points = vtk.vtkPoints()
        points.SetData(self._array("points", surface.shifted(frame["base_position"])))
        polydata.SetPoints(points)
        cells = vtk.vtkCellArray()
        offsets = np.cumsum([0, *(len(face) for face in surface.faces)])
        connectivity = np.fromiter((i for face in surface.faces for i in face), dtype=np.int64, count=offsets[-1])
        cells.SetData(vtk.numpy_to_vtkIdTypeArray(offsets, deep=True),
                      vtk.numpy_to_vtkIdTypeArray(connectivity, deep=True))
        (polydata.SetLines if surface.lines else polydata.SetPolys)(cells)
        if surface.moves_with_base:
            velocity = np.zeros((len(surface.vertices), 3))
            velocity[:, 2] = float(frame["base_velocity"])
            polydata.GetPointData().AddArray(self._array("velocity", velocity))
        return polydata

    def _array(self, name, values):
        array = self.vtk.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        array.SetName(name)
        return array

    def _names(self, name, names):
        array = self.vtk.vtkStringArray()
        array.SetName(name)
        for text in names:
            array.InsertNextValue(str(text))
        return array

    def _save(self, polydata, path):
        self.writer.SetFileName(str(path))
        self.writer.SetInputData(polydata)
        if not self.writer.Write():
            raise OSError(f"VTK could not write {path}")

    def close(self):
        for index in self.indices:
            index.close()


def _file_keys(surfaces):
    """The name of each surface's files: its ``key``, other characters than letters, digits and
    ``_`` replaced by ``_``, numbered (``_2``, …) where it repeats an earlier one or is ``grains``."""
    keys = []
    for surface in surfaces:
        key = re.sub(r"\W", "_", surface.key, flags=re.ASCII) or "surface"
        unique, n = key, 1
        while unique in keys or unique == "grains":
            n += 1
            unique = f"{key}_{n}"
        keys.append(unique)
    return keys


def _vtk():
    """The VTK classes the writer uses, as one namespace; InputError if vtk is not installed."""
    from types import SimpleNamespace

    try:
        from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
        from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
        from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    except ImportError:
        raise InputError("the vtk output needs the vtk package: pip install 'granflow[viewers]'") from None
    return SimpleNamespace(**{cls.__name__: cls for cls in (
        numpy_to_vtk, numpy_to_vtkIdTypeArray, vtkPoints, vtkStringArray, vtkCellArray, vtkPolyData,
        vtkXMLPolyDataWriter)})
