"""The one lock that every granflow call into the netCDF-C library holds.

netCDF-C, and the HDF5 library under its netCDF-4 files, are not thread-safe, and
netCDF4-python releases the GIL around many of its calls: two threads in netCDF at once, even
on two different files, can crash the process (netCDF4-python issues #1192 and #1405; PyPI's
wheels do). Runs share a process when a dask worker has several threads or a cluster runs in
the client's process, and a sweep's client reads a finished point while the next one writes,
so the writer, the readers and the exporters take ``LOCK`` around their netCDF calls. It is
re-entrant: a reader called while the lock is held takes it again.
"""
import threading

LOCK = threading.RLock()
"""Held around every granflow call into ``netCDF4`` (opening, reading, writing, closing)."""
