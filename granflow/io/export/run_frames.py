"""The frames of a granflow run file, read for a viewer: ``granflow export`` and ``granflow animate``.

A run file is netCDF-3, synced once per frame: its record count is rewritten at each sync, after
the frame's data, so a file still being written, or left by a killed run, opens with every frame
up to the last sync. ``RunFrames`` reads those frames (in blocks, so a file of any length fits
in memory), drops a trailing frame that is only partly filled (missing values), and selects
frames (``parse_frames``) and one replica. Each frame is the dict a run passes to
``Writer.write_frame``: ``time`` (s), ``position`` (m, (N, 3)), ``velocity`` (m/s, (N, 3)),
``base_position`` (m), ``base_velocity`` (m/s), and ``angular_velocity`` (rad/s, (N, 3)) and
``image`` (periodic image counts, (N, 3), a periodic cell's) when the file has those variables. ``scene`` is the run's cell and base (``granflow.io.export.scene``),
``layout`` the one ``granflow.io.layout.output_layout`` gives a
writer, for the selected grains, plus ``grain`` (their numbers in the file) and, when the file
has a ``grain_species`` variable (integer codes named by CF ``flag_values``/``flag_meanings``,
or text), ``species`` (a name per grain).
"""
from pathlib import Path

import netCDF4
import numpy as np

from granflow.errors import InputError
from granflow.io.export.scene import scene_of
from granflow.io.netcdf import grain_every
from granflow.io.netcdf_lock import LOCK
from granflow.io.result_files import RUN, open_result

FRAME_FIELDS = ("time", "position", "velocity", "base_position", "base_velocity")
"""Per-frame variables every run file has."""

ROTATION = "angular_velocity"
"""Per-frame variable (time, grain, xyz), rad/s, that a run of rotating grains has."""

IMAGE = "image"
"""Per-frame variable (time, grain, xyz), periodic image counts, that a run in a periodic cell has."""

SPECIES = "grain_species"
"""Per-grain variable (grain) naming each grain's species, if the run has several."""

GRAIN_FIELDS = ("grain_radius", "grain_mass")
"""Per-grain constants every run file has."""

BLOCK_BYTES = 1 << 24
"""Frames are read this many bytes of per-grain values at a time."""


def parse_frames(text):
    """The frame selection ``START:STOP:STEP`` (Python slice rules: each part optional, negative
    counts from the end; STEP at least 1), or ``K`` (frame K alone), as a slice; InputError if
    ``text`` is not one."""
    parts = text.split(":")
    try:
        if len(parts) > 3:
            raise ValueError(text)
        start, stop, step = (int(part) if part.strip() else None for part in [*parts, "", ""][:3])
        if (step is not None and step < 1) or (len(parts) == 1 and start is None):
            raise ValueError(text)
    except ValueError:
        raise InputError(f"--frames {text!r}: expected START:STOP:STEP (integers, each optional; STEP at least 1) "
                         "or one frame index") from None
    return slice(start, start + 1 or None) if len(parts) == 1 else slice(start, stop, step)


class RunFrames:
    """The complete frames of the run file ``path``, the ``frames`` slice of them (None: all),
    of replica ``replica`` (None: every grain). InputError, naming it, for a missing file, a
    file that is not a granflow run output (or lacks its frame variables, or is truncated), a
    selection outside the file, a replica it does not have. Use as a context manager (the file
    stays open while frames are read)."""

    def __init__(self, path, frames=None, replica=None):
        self.path = str(path)
        if not Path(path).is_file():
            raise InputError(f"{path}: no such file")
        result = open_result(path)
        if result.kind != RUN:
            raise InputError(f"{path}: {'a ' + result.kind if result.kind else 'not a granflow result file'}, "
                             "not a run output (granflow run writes one)")
        with LOCK:
            self._open(path, frames, replica, result.attributes)

    def _open(self, path, frames, replica, attributes):
        """Open ``path`` and read its layout and selection (with ``LOCK`` held)."""
        self.dataset = netCDF4.Dataset(path)
        try:
            self._check_layout()
            self.count = self._complete_frames()
            self.dataset.set_auto_mask(False)  # complete frames have no missing values
            self.indices = self._select(frames)
            self.grains, replicas, grain_replica = self._grains(replica)
            self.layout = self._layout(attributes, replicas, grain_replica)
            self.scene = self._scene()
        except BaseException:
            self.dataset.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        with LOCK:
            if self.dataset.isopen():
                self.dataset.close()

    def __len__(self):
        return len(self.indices)

    def __iter__(self):
        """The selected frames in order, read in blocks of about ``BLOCK_BYTES``."""
        size = max(1, BLOCK_BYTES // (len(self.grains) * 3 * 8 * len(self._grain_fields) or 1))
        for begin in range(0, len(self.indices), size):
            yield from self._block(self.indices[begin:begin + size])

    def frame(self, k):
        """Frame ``k`` of the file (an index into all its complete frames), selected grains only."""
        return next(self._block(range(k, k + 1)))

    @property
    def _grain_fields(self):
        return ("position", "velocity", *(name for name in (ROTATION, IMAGE) if name in self.dataset.variables))

    def _block(self, indices):
        """The frames ``indices`` (a range), read with one access per variable."""
        ds, where = self.dataset, slice(indices.start, indices.stop, indices.step)
        with LOCK:
            block = {name: ds[name][where] for name in ("time", "base_position", "base_velocity")}
            block.update({name: ds[name][where][:, self.grains] for name in self._grain_fields})
        for j in range(len(indices)):
            yield {name: values[j] for name, values in block.items()}

    def _check_layout(self):
        """InputError unless the file has the variables of a run's frames and all its records."""
        missing = [name for name in (*FRAME_FIELDS, *GRAIN_FIELDS) if name not in self.dataset.variables]
        if missing and "run_id" in self.dataset.ncattrs() and missing[0] in ("position", "velocity"):
            raise InputError(f"{self.path}: no variable {missing[0]} (the run left it out: output.fields); the "
                             "viewers need position and velocity")
        if missing:
            raise InputError(f"{self.path}: no variable {missing[0]} (not the output of a granflow run)")
        if self.dataset.file_format.startswith("NETCDF3") and not _maps_completely(self.path):
            raise InputError(f"{self.path}: shorter than its header says (truncated: copied while being written, "
                             "or its disk filled up?)")

    def _complete_frames(self):
        """Frames up to the last sync, less trailing ones with missing values (a record the
        file counts but that was not filled before the writer stopped)."""
        ds = self.dataset
        count = len(ds.dimensions["time"])
        while count and any(np.ma.is_masked(ds[name][count - 1]) for name in FRAME_FIELDS):
            count -= 1
        if not count:
            raise InputError(f"{self.path}: has no complete frame yet")
        return count

    def _select(self, frames):
        """The file's frame indices the slice ``frames`` selects, of those that hold the grains (every
        ``grain_every``-th); InputError if its start is not a frame of the file, its stop beyond the
        end, or it selects none."""
        frames, n = frames or slice(None), self.count
        inside = ((frames.start is None or -n <= frames.start < n)
                  and (frames.stop is None or -n <= frames.stop <= n))
        every = grain_every(self.dataset)
        indices = [k for k in range(n)[frames] if k % every == 0]
        if not (inside and indices):
            held = f"; the grains are on every {every} frames from 0" if every > 1 else ""
            raise InputError(f"{self.path}: --frames {_text(frames)} is outside the file's {n} complete frames "
                             f"(0 to {n - 1}{held})")
        step = indices[1] - indices[0] if len(indices) > 1 else 1  # still evenly spaced
        return range(indices[0], indices[-1] + 1, step)

    def _grains(self, replica):
        """(grain indices, replica count, replica of each selected grain) for ``replica``."""
        ds = self.dataset
        grain_replica = (np.asarray(ds["grain_replica"][:]) if "grain_replica" in ds.variables
                         else np.zeros(len(ds.dimensions["grain"]), dtype=int))
        replicas = int(grain_replica.max()) + 1
        if replica is None:
            return np.arange(len(grain_replica)), replicas, grain_replica
        if not 0 <= replica < replicas:
            raise InputError(f"{self.path}: no replica {replica} (the run has {replicas}: 0 to {replicas - 1})")
        grains = np.flatnonzero(grain_replica == replica)
        return grains, 1, np.zeros(len(grains), dtype=int)

    def _layout(self, attributes, replicas, grain_replica):
        ds, grains = self.dataset, self.grains
        layout = {"grains": len(grains), "grain": grains, "radius": np.asarray(ds["grain_radius"][:])[grains],
                  "mass": np.asarray(ds["grain_mass"][:])[grains], "replicas": replicas,
                  "grain_replica": grain_replica, "attributes": attributes}
        if SPECIES in ds.variables:
            layout["species"] = species_names(ds[SPECIES])[grains]
        return layout


    def _scene(self):
        """The run's cell and base (``granflow.io.export.scene``); InputError naming the file."""
        try:
            return scene_of(self.layout)
        except InputError as exc:
            raise InputError(f"{self.path}: {exc}") from None


def species_names(variable):
    """The species name of each grain from the netCDF variable ``variable``: text (blanks
    replaced by ``_``), or integer codes named by the CF ``flag_values``/``flag_meanings``
    attributes (else the code itself)."""
    values = variable[:]
    if values.dtype.kind in "SU" or values.dtype == object:
        text = netCDF4.chartostring(values) if values.dtype.kind == "S" and values.ndim > 1 else values
        return np.array(["_".join(str(name).split()) for name in np.ravel(text)], dtype=object)
    codes = np.asarray(values).astype(int)
    names = dict(zip(np.ravel(getattr(variable, "flag_values", [])).astype(int),
                     str(getattr(variable, "flag_meanings", "")).split()))
    return np.array([names.get(code, str(code)) for code in codes], dtype=object)


def _maps_completely(path):
    """Whether the netCDF-3 file ``path`` holds all the data its header declares: netCDF-C reads
    the missing end of a truncated file as zeros, scipy's netCDF-3 reader refuses to map it."""
    import warnings

    from scipy.io import netcdf_file

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # scipy's note on closing a memory map with live views
            netcdf_file(path, "r", mmap=True).close()
    except (ValueError, TypeError, OSError):
        return False
    return True


def _text(frames):
    """``frames`` as the START:STOP[:STEP] text it was given as."""
    parts = (frames.start, frames.stop) + ((frames.step,) if frames.step else ())
    return ":".join("" if part is None else str(part) for part in parts)
