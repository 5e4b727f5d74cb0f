"""A ParaView collection file (.pvd): the time series index of a set of VTK XML files.

VTK writes each dataset but has no writer for the collection that ParaView opens as a time
series (ParaView's own ``vtkPVDReader`` reads it), so it is written here: ``<VTKFile
type="Collection">`` with one ``<DataSet timestep= part= file=/>`` per dataset, times in s, files
relative to the index. Entries are appended one time step at a time, and the closing tags are
rewritten after each, so the file is complete XML whenever a frame has been written.
"""
from pathlib import Path

HEADER = b'<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n  <Collection>\n'
FOOTER = b"  </Collection>\n</VTKFile>\n"


class PvdIndex:
    """The collection file ``path``, created empty (an existing one is replaced)."""

    def __init__(self, path):
        self.path = Path(path)
        self.file = open(self.path, "wb")
        self._append(HEADER)

    def add(self, time, files):
        """Index ``files`` (paths, one per part, in part order) at time ``time`` (s)."""
        from xml.sax.saxutils import quoteattr  # on use: it imports urllib (60 ms of every run's start)

        self._append(b"".join(
            f"    <DataSet timestep={quoteattr(repr(float(time)))} part=\"{part}\" "
            f"file={quoteattr(Path(file).relative_to(self.path.parent).as_posix())}/>\n".encode()
            for part, file in enumerate(files)))

    def _append(self, entries):
        """Write ``entries`` where the closing tags were, then the closing tags again."""
        self.file.write(entries)
        end = self.file.tell()
        self.file.write(FOOTER)
        self.file.truncate()
        self.file.flush()
        self.file.seek(end)

    def close(self):
        if not self.file.closed:
            self.file.close()
