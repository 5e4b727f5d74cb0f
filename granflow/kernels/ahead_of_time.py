"""Ahead-of-time copies of the compiled kernel: extension modules that load without numba.

A run's first use of a kernel (a combination of contact laws and an integrator) compiles it
with numba's JIT, then builds the same functions, at the argument types that run used, into a
CPython extension module with ``numba.pycc`` (about 7 s, needs a C compiler) under
``granflow.cache`` ``kernels/``. Later runs import that module directly: no numba import and no
JIT cache load, which is most of a run's start-up (about 0.7 s of 1 s on the 40-grain bed). The
module is compiled for this machine's CPU without reference counting, exactly as the JIT kernel,
and its results are the JIT kernel's bit for bit (tested).

Its name carries the kernel source's digest, the integrator, the CPU and the Python and numba
versions, so an edited law, template or toolchain gets a new module, never a stale one. If the
build fails (no C compiler; or a numba without ``numba.pycc``, which numba has marked "pending
deprecation" since 0.57) the run goes on with the JIT kernel, with one warning; the reason is
kept beside the cache so that later runs do not try again. ``GRANFLOW_AHEAD_OF_TIME=0`` turns
the builds off (modules already built still load): the test suite does, as its runs compile many
kernels that no later run uses.
"""
import hashlib
import importlib.machinery
import importlib.metadata
import importlib.util
import os
import platform
import sys
import tempfile
import warnings

from granflow.cache import cache_dir, write_atomically
from granflow.errors import ConfigError

ENTRY_POINTS = {"verlet": ("run_verlet",), "gear": ("run_verlet", "run_gear")}
"""The kernel functions an ahead-of-time module exports, per integrator."""


def module_name(kernel_digest, integrator):
    """The extension module's name for a kernel source digest and integrator key."""
    toolchain = f"{sys.version_info[:2]} {_numba_version()} {_cpu_fingerprint()}"
    tag = hashlib.sha256(f"{kernel_digest} {integrator} {toolchain}".encode()).hexdigest()[:16]
    return f"granflow_aot_{tag}"


def load(kernel_digest, integrator):
    """The ahead-of-time module for this kernel, or None when none has been built."""
    name = module_name(kernel_digest, integrator)
    if name in sys.modules:
        return sys.modules[name]
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    path = cache_dir("kernels") / f"{name}{suffix}"
    if not path.exists():
        return None
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[name] = module
    return module


def build_failure(kernel_digest, integrator):
    """Why this module's build failed on this machine, or None if it did not fail."""
    marker = _failure_marker(kernel_digest, integrator)
    return marker.read_text(encoding="utf-8").strip() if marker.exists() else None


def _failure_marker(kernel_digest, integrator):
    return cache_dir("kernels") / f"{module_name(kernel_digest, integrator)}.failed"


BUILD_SWITCH = "GRANFLOW_AHEAD_OF_TIME"
"""Environment variable: ``0`` builds no ahead-of-time modules, ``1`` (or unset) builds them."""


def builds_enabled():
    """Whether runs build ahead-of-time modules (``$GRANFLOW_AHEAD_OF_TIME``, default on)."""
    value = os.environ.get(BUILD_SWITCH, "1")
    if value not in ("0", "1"):
        raise ConfigError(f"${BUILD_SWITCH}", f"must be 0 or 1, got {value!r}")
    return value == "1"


def build_once(kernels, kernel_digest, integrator):
    """``build``, unless a build of this module already failed on this machine (the reason is
    kept in ``NAME.failed``; delete it to retry). A failure draws one warning."""
    marker = _failure_marker(kernel_digest, integrator)
    if marker.exists():
        return
    problem = build(kernels, kernel_digest, integrator)
    if problem is not None:
        write_atomically(marker, problem + "\n")
        warnings.warn(f"could not build the ahead-of-time kernel ({problem}); runs use numba's JIT kernel "
                      f"(see {marker})")


def build(kernels, kernel_digest, integrator):
    """Build the ahead-of-time module from the JIT ``kernels`` module, whose ``ENTRY_POINTS``
    have been compiled (their first signatures are exported). Returns the error message when
    the build fails, else None."""
    name = module_name(kernel_digest, integrator)
    target = cache_dir("kernels")
    with tempfile.TemporaryDirectory(dir=target) as scratch:
        try:
            _compile(kernels, integrator, name, scratch)
        except Exception as exc:  # no compiler, pycc gone, a linker error: they share no base class
            message = str(exc).strip()
            return f"{type(exc).__name__}: {message.splitlines()[0] if message else ''}"
        built = [entry for entry in os.listdir(scratch) if entry.startswith(name)]
        if not built:
            return "pycc produced no module"
        os.replace(os.path.join(scratch, built[0]), target / built[0])  # atomic for concurrent runs
    return None


def _compile(kernels, integrator, name, directory):
    """Compile the integrator's entry points of ``kernels`` into extension module ``name``."""
    import llvmlite.binding as llvm

    with warnings.catch_warnings():  # pycc is "pending deprecation" (numba 0.57): see the module docstring
        warnings.simplefilter("ignore")
        from numba.pycc import CC
    compiler = CC(name)
    compiler.output_dir = directory
    compiler.target_cpu = llvm.get_host_cpu_name()
    compiler.use_nrt = False  # as the JIT kernel (_nrt=False): it allocates nothing
    for entry in ENTRY_POINTS[integrator]:
        dispatcher = getattr(kernels, entry)
        signature = dispatcher.signatures[0]
        compiler.export(entry, dispatcher.overloads[signature].signature)(dispatcher.py_func)
    compiler.compile()


def _numba_version():
    try:
        return importlib.metadata.version("numba")
    except importlib.metadata.PackageNotFoundError:
        return "none"


def _cpu_fingerprint():
    """This machine's CPU model and instruction-set flags (the module is built for them)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as handle:
            lines = [line for line in handle if line.startswith(("model name", "flags"))]
        return hashlib.sha256("".join(sorted(set(lines))).encode()).hexdigest()[:12]
    except OSError:
        return f"{platform.machine()} {platform.processor()}"
