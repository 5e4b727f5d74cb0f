"""A run's outputs: its record (the writer of ``output.format``, netCDF by default) and the viewer
outputs of ``output.extra`` (frames-only writers, ``granflow.io.export``) written beside it,
frame for frame, as the run goes.

The record is what summaries, ``--resume`` and sweeps read; viewer outputs are not reopened: a
resumed run starts them afresh and writes the record's frames so far to them, so that each
always matches the record frame for frame.
"""
from granflow.errors import ConfigError, InputError


class RunOutputs:
    """The Writer contract (``open``, ``reopen``, ``write_frame``, ``write_summary``, ``close``,
    ``frames``) over the record and the viewer outputs of a config's ``output`` section."""

    def __init__(self, output, registry):
        self.record = registry.get("writer", output.format)()
        if getattr(self.record, "frames_only", False):
            raise ConfigError("output.format", f"{output.format} writes frames only: give it in output.extra "
                                               f"(the run's record is a netcdf file)")
        self.viewers = [(_viewer_writer(registry, entry.format, f"output.extra.{k}.format"), entry.path)
                        for k, entry in enumerate(output.extra)]

    @property
    def frames(self):
        """Frames in the record."""
        return self.record.frames

    def open(self, path, layout):
        """Create every viewer output, then the record at ``path``, for a run of ``layout`` (a
        viewer path that cannot be written leaves no record behind)."""
        self.grain_every = layout["grain_every"]
        for viewer, target in self.viewers:
            viewer.open(target, layout)
        self.record.open(path, layout)

    def reopen(self, path, frames, run_id, layout):
        """Reopen the record after its first ``frames`` frames (a resumed run of ``run_id``) and
        start every viewer output afresh with those frames."""
        from granflow.io.export import RunFrames, write_frames

        self.grain_every = layout["grain_every"]
        self.record.reopen(path, frames, run_id)
        for viewer, target in self.viewers:
            viewer.open(target, layout)
            if frames:
                with RunFrames(path, slice(0, frames)) as done:
                    write_frames(viewer, done)

    def write_frame(self, frame):
        shown = self.record.frames % self.grain_every == 0  # the viewers get the frames with the grains
        self.record.write_frame(frame)
        for viewer, _ in (self.viewers if shown else ()):
            viewer.write_frame(frame)

    def write_summary(self, variables):
        self.record.write_summary(variables)

    def close(self):
        self.record.close()
        for viewer, _ in self.viewers:
            viewer.close()


class NoOutputs:
    """The Writer contract writing nothing: the outputs of a run's MPI ranks other than the
    first (``run.backend: lammps`` on several ranks, each running the same Simulation)."""

    frames = 0

    def open(self, path, layout):
        pass

    def reopen(self, path, frames, run_id, layout):
        pass

    def write_frame(self, frame):
        pass

    def write_summary(self, variables):
        pass

    def close(self):
        pass


def _viewer_writer(registry, name, key):
    """A new frames-only writer ``name``; ConfigError at ``key`` if it is not one."""
    try:
        cls = registry.get("writer", name)
    except InputError as exc:
        raise ConfigError(key, str(exc)) from None
    if not getattr(cls, "frames_only", False):
        raise ConfigError(key, f"{name} is the run's record format, not a viewer output (e.g. ovito, vtk)")
    return cls()
