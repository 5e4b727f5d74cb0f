"""The netCDF writer: CF-described variables, an unlimited ``time`` dimension, a sync per frame.

The file is netCDF-3 (64-bit offset) by default: records are appended and the record count in
the header is rewritten on every sync, so a process killed between frames leaves a file that
opens with every frame up to the last flush. A large bed may choose the per-grain fields each
frame writes (``output.fields``) and ``output.compression`` > 0: a netCDF-4 (HDF5) file whose
per-grain fields are zlib-compressed (with the byte shuffle) in chunks of one frame, which xarray
and netCDF4 read a frame at a time, and written on every ``output.grain_every``-th frame only
(attribute ``grain_every``; the frames between are left unwritten, read as missing values, and
take no space). HDF5 gives up the kill-safety: a process killed during a
flush can leave the file unreadable, so a long compressed run should keep checkpoints (a resume
rewrites the frames after its checkpoint).
"""
import os

import netCDF4
import numpy as np

from granflow.errors import InputError
from granflow.io.base import Writer
from granflow.io.netcdf_lock import LOCK
from granflow.io.netcdf_reader import read_dataset

FRAME_VARIABLES = {
    # name: (dimensions, units, long_name); "replica" is dropped from runs of one replica
    "time": (("time",), "s Since 1970-01-01", "simulation time"),
    "position": (("time", "grain", "xyz"), "m", "grain centre position"),
    "velocity": (("time", "grain", "xyz"), "m s-1", "grain velocity"),
    "base_position": (("time",), "m", "base height z_b"),
    "base_velocity": (("time",), "m s-1", "base velocity u_b"),
    "kinetic_energy": (("time", "replica"), "J", "total kinetic energy of the grains"),
    "potential_energy": (("time", "replica"), "J", "total gravitational potential energy of the grains"),
    "elastic_energy": (("time", "replica"), "J", "elastic energy stored in the contacts"),
    "base_work": (("time", "replica"), "J", "work done by the base since the measurement started"),
    "dissipated_energy": (("time", "replica"), "J", "energy dissipated in contacts since the measurement started"),
}

ROTATION_VARIABLES = {
    "angular_velocity": (("time", "grain", "xyz"), "rad s-1", "grain angular velocity"),
}
"""The frame variables of a run whose grains rotate (it has tangential or rolling sub-models)."""

PERIODIC_VARIABLES = {
    "image": (("time", "grain", "xyz"), "1", "periodic image count: the unwrapped position is position + image "
                                             "times the cell's period along each periodic axis"),
}
"""The frame variables of a run in a periodic cell (``position`` is then wrapped into the box)."""

LID_VARIABLES = {
    "lid_work": (("time", "replica"), "J", "work done by the lid since the measurement started"),
}
"""The frame variables of a run whose lid moves with the base."""

TIME_ATTRIBUTES = {
    "standard_name": "time",
    "axis": "T",
    "comment": "seconds of simulated time since the start of the run; the 1970-01-01 epoch only "
               "satisfies CF 4.4 (a time coordinate's units need a reference date) and means no date. "
               "'Since' is capitalised: UDUNITS-2, cftime and the CF checker read it as 'since', "
               "while xarray decodes only a lower-case 'since', so xr.open_dataset gives ds.time as "
               "float seconds (not datetime64 rounded to 1 us)",
}
"""The CF attributes of the ``time`` coordinate beyond its units and long_name."""


class NetcdfWriter(Writer):
    """Writes ``FRAME_VARIABLES`` (and ``ROTATION_VARIABLES`` when the grains rotate) per frame
    and the summaries as scalar (or small) variables."""

    name = "netcdf"
    extension = ".nc"

    def __init__(self):
        self.dataset = None
        self.frames = 0

    def open(self, path, layout):
        """Create the run file ``path`` (see ``check_output_path``: only a granflow run output is
        replaced); InputError if it cannot be written."""
        check_output_path(path)
        with LOCK:
            self.dataset = self._create(path, layout)

    @staticmethod
    def _create(path, layout):
        """The new run file ``path`` with its dimensions, variables and attributes, synced."""
        compression = layout["compression"]
        try:
            ds = netCDF4.Dataset(path, "w", format="NETCDF4" if compression else "NETCDF3_64BIT_OFFSET")
        except OSError as exc:
            raise InputError(f"{path}: cannot write the output ({exc.strerror or exc})") from None
        ds.createDimension("time", None)
        ds.createDimension("grain", layout["grains"])
        ds.createDimension("xyz", 3)
        replicas = layout["replicas"]
        if replicas > 1:
            ds.createDimension("replica", replicas)
            _define(ds, "grain_replica", ("grain",), "1", "replica of each grain", "i4")[:] = layout["grain_replica"]
        fields = set(layout["fields"])
        if "position" in fields:
            fields |= set(PERIODIC_VARIABLES)  # the image counts unwrap the positions
        storage = {"zlib": True, "complevel": compression, "shuffle": True, "chunksizes": (1, layout["grains"], 3),
                   "fill_value": True} if compression else {}  # an explicit _FillValue: xarray masks the frames between
        for name, (dims, units, long_name) in FRAME_VARIABLES.items():
            if name in fields or "grain" not in dims:
                _define(ds, name, tuple(d for d in dims if d != "replica" or replicas > 1), units, long_name,
                        **(storage if "grain" in dims else {}))
        if layout.get("inertia") is not None:
            for name, (dims, units, long_name) in ROTATION_VARIABLES.items():
                if name in fields:
                    _define(ds, name, dims, units, long_name, **storage)
            _define(ds, "grain_moment_of_inertia", ("grain",), "kg m2", "grain moment of inertia")[:] = \
                layout["inertia"]
        for wanted, variables, kind in ((layout.get("periodic") and "position" in fields, PERIODIC_VARIABLES, "i4"),
                                        (layout.get("moving_lid"), LID_VARIABLES, "f8")):
            for name, (dims, units, long_name) in (variables.items() if wanted else ()):
                _define(ds, name, tuple(d for d in dims if d != "replica" or replicas > 1), units, long_name, kind,
                        **(storage if "grain" in dims else {}))
        ds["time"].setncatts(TIME_ATTRIBUTES)
        _define(ds, "xyz", ("xyz",), "1", "Cartesian component (0: x, 1: y, 2: z up)", "i4")[:] = [0, 1, 2]
        _define(ds, "grain_radius", ("grain",), "m", "grain radius")[:] = layout["radius"]
        _define(ds, "grain_mass", ("grain",), "kg", "grain mass")[:] = layout["mass"]
        if len(layout["species_names"]) > 1:  # a one-species bed's file is as it always was
            species = _define(ds, "grain_species", ("grain",), "1", "grain species", "i4")
            species[:] = layout["species_index"]
            species.setncatts({"flag_values": np.arange(len(layout["species_names"]), dtype="i4"),
                               "flag_meanings": " ".join(layout["species_names"])})
        ds.setncatts(layout["attributes"])
        ds.grain_every = np.int32(layout["grain_every"])
        ds.sync()
        return ds

    def reopen(self, path, frames, run_id):
        """Open the run file ``path`` to continue after its first ``frames`` frames (the frames
        written after the checkpoint are written again, identically); InputError unless it is
        the file of the run ``run_id`` (its ``run_id`` attribute) with at least that many frames."""
        with LOCK:
            self.dataset, self.frames = self._reopen(path, frames, run_id), frames

    @staticmethod
    def _reopen(path, frames, run_id):
        try:
            ds = netCDF4.Dataset(path, "a")
        except OSError as exc:
            raise InputError(f"{path}: cannot reopen the output to resume ({exc.strerror or exc})") from None
        found = getattr(ds, "run_id", None)
        written = len(ds.dimensions["time"]) if "time" in ds.dimensions else 0
        if found != run_id or written < frames:
            ds.close()
            why = (f"the file has {written} frames, the checkpoint {frames}" if found == run_id
                   else f"the checkpoint is of run {run_id}, the file of run {found}" if found
                   else "the file has no run_id")
            raise InputError(f"{path}: the checkpoint does not belong to this file ({why}); "
                             f"run without --resume to start afresh")
        return ds

    def write_frame(self, frame):
        ds, k = self.dataset, self.frames
        every = (*FRAME_VARIABLES, *ROTATION_VARIABLES, *PERIODIC_VARIABLES, *LID_VARIABLES)
        grains = k % grain_every(ds) == 0  # the per-grain fields' frame (netCDF-4 leaves the others unwritten)
        with LOCK:
            for name in (name for name in every if name in ds.variables  # those the file was made with
                         and (grains or "grain" not in ds[name].dimensions)):
                target = ds[name]
                target[k] = np.reshape(frame[name], target.shape[1:])  # one replica: (1,) -> scalar
            ds.sync()
        self.frames += 1

    def write_summary(self, variables):
        with LOCK:
            write_variables(self.dataset, variables)
            self.dataset.sync()

    def write_dataset(self, path, variables, attributes):
        """A netCDF-4 file of ``variables`` (text values allowed), written to ``path``.part and
        renamed, so a reader never sees half a file."""
        partial = f"{path}.part"
        try:
            with LOCK, netCDF4.Dataset(partial, "w", format="NETCDF4") as ds:
                ds.setncatts(attributes)
                write_variables(ds, variables)
            os.replace(partial, path)
        except OSError as exc:
            raise InputError(f"{path}: cannot write the file ({exc.strerror or exc})") from None

    def read_dataset(self, path, names=None):
        return read_dataset(path, names)

    def add_attributes(self, path, attributes):
        with LOCK, netCDF4.Dataset(path, "a") as ds:
            ds.setncatts(attributes)

    def close(self):
        with LOCK:
            if self.dataset is not None and self.dataset.isopen():
                self.dataset.close()


def grain_every(ds):
    """The frames of the run file ``ds`` that hold its per-grain fields: every this many (1 in a
    file written before ``output.grain_every``)."""
    return int(getattr(ds, "grain_every", 1))


def check_output_path(path):
    """InputError unless ``path`` may receive a new run file: not a directory, in a folder that
    exists, and either absent or a granflow run output (a netCDF file with the
    ``granflow_version`` attribute and the frames of a run), which is then replaced; any other
    file is kept."""
    from pathlib import Path

    from granflow.io.result_files import RUN, open_result

    target = Path(path)
    if target.is_dir():
        raise InputError(f"{path}: is a directory; give the output file's name")
    if not target.parent.is_dir():
        raise InputError(f"{path}: the folder {target.parent} does not exist")
    if target.exists():
        try:
            result = open_result(path)
            replaceable = result.kind == RUN and "granflow_version" in result.attributes
        except InputError:
            replaceable = False
        if not replaceable:
            raise InputError(f"{path}: exists and is not a granflow run output; not replacing it "
                             f"(remove it, or choose another output file)")


def write_variables(ds, variables):
    """Define and fill each ``granflow.variable.Variable`` of ``variables`` (name -> Variable) in
    the open dataset ``ds``, creating its dimensions; a name already defined (a resumed run that
    had already finished) is filled again. Integers are written as i4, text as strings
    (netCDF-4 only), the rest as f8; the masked entries of a masked array as missing values."""
    for name, variable in variables.items():
        value = np.asanyarray(variable.value)  # a masked array keeps its mask: missing entries
        empty = value.size == 0 and value.ndim > 0
        if empty:  # netCDF-3 has no zero-length fixed dimension: one missing entry instead
            value = np.ma.masked_all((1,) * value.ndim, dtype=value.dtype)
        for dim, size in zip(variable.dims, value.shape):
            if dim not in ds.dimensions:
                ds.createDimension(dim, size)
        dtype = _netcdf_type(value)
        if name in ds.variables:
            ds[name][...] = value
            continue
        target = _define(ds, name, variable.dims, variable.units, variable.long_name, dtype)
        if empty:
            target.comment = "no entries in this run (the one element is missing)"
        for key, attribute in variable.attributes.items():
            target.setncattr(key, np.asarray(attribute, dtype=dtype) if key == "flag_values" else attribute)
        target[...] = np.asarray(value, dtype=object) if dtype is str else value


def _netcdf_type(value):
    if value.dtype.kind in "US" or (value.dtype.kind == "O" and value.size and isinstance(value.flat[0], str)):
        return str
    return "i4" if np.issubdtype(value.dtype, np.integer) else "f8"


def _define(ds, name, dims, units, long_name, dtype="f8", **storage):
    """A new variable of ``ds``; ``storage``: netCDF-4's compression and chunking arguments."""
    variable = ds.createVariable(name, dtype, dims, **storage)
    if units:
        variable.units = units
    variable.long_name = long_name
    return variable
