"""granflow's on-disk cache: generated kernels, calibrated dampings and impact overlaps, keyed on
source code.

Everything lives under ``$GRANFLOW_CACHE_DIR`` (default ``~/.cache/granflow``); deleting it
costs only recompilation and recalibration. Keys include a digest of the code that produced an
entry, so an edited contact law or integrator never reuses a stale result.
"""
import contextlib
import functools
import hashlib
import inspect
import json
import os
from pathlib import Path

try:
    import fcntl
except ImportError:  # not on a POSIX system
    fcntl = None


def cache_dir(kind):
    """The cache directory for entries of ``kind`` (e.g. ``"kernels"``), created if missing."""
    directory = Path(os.environ.get("GRANFLOW_CACHE_DIR", Path.home() / ".cache" / "granflow")) / kind
    directory.mkdir(parents=True, exist_ok=True)
    return directory


@functools.cache
def source_digest(*objects):
    """A short digest of the source code of functions, classes or modules (read once per process)."""
    code = "".join(inspect.getsource(item) for item in objects)
    return hashlib.sha256(code.encode()).hexdigest()[:16]


def write_atomically(path, text):
    """Write ``text`` to ``path`` so that concurrent readers never see a partial file."""
    temporary = path.with_suffix(f".{os.getpid()}.tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(path)


@contextlib.contextmanager
def exclusive(path):
    """Hold an exclusive lock on the file ``path`` (created if missing) against other processes
    (``flock``; released when the block ends or the process dies). Where the system has no
    ``fcntl`` (not POSIX), the block runs unlocked."""
    if fcntl is None:
        yield
        return
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def cached_float(kind, fields, compute):
    """``compute()`` (a float) memoised on disk under ``kind``, keyed on ``fields`` (a dict of
    plain data, the digest of the code that computes it among them): a later process with the
    same key reads it back exactly instead of computing it."""
    key = json.dumps(fields, sort_keys=True)
    path = cache_dir(kind) / f"{hashlib.sha256(key.encode()).hexdigest()[:24]}.json"
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        if stored["key"] == key:
            return float.fromhex(stored["value"])
    except (OSError, ValueError, KeyError):
        pass
    value = float(compute())
    write_atomically(path, json.dumps({"key": key, "value": value.hex()}))
    return value
