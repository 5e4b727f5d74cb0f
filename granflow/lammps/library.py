"""Loading LAMMPS' Python module (the PyPI wheel ``lammps[mpi]``, GRANULAR package included)."""
import ctypes
import importlib.util
from importlib import metadata

from granflow.errors import ConfigError


def _load_mpi():
    """Load the MPICH library of the ``mpich`` wheel that LAMMPS' library links to: the wheel's
    ``lmp`` launcher puts it on LD_LIBRARY_PATH, which a Python process that imports the module
    does not have."""
    try:
        files = metadata.files("mpich") or []
    except metadata.PackageNotFoundError:
        return
    for path in files:
        if path.name.startswith("libmpi.so."):
            ctypes.CDLL(str(path.locate()), mode=ctypes.RTLD_GLOBAL)
            return


def lammps_available():
    """Whether LAMMPS' Python module is installed."""
    return importlib.util.find_spec("lammps") is not None


def open_lammps():
    """A LAMMPS instance with no screen or log output, on every MPI rank of the process's world
    (``mpirun -n K``: through mpi4py when K > 1), and this process's rank. A ConfigError at
    ``run.backend`` if LAMMPS is not installed or lacks the GRANULAR package."""
    if not lammps_available():
        raise ConfigError("run.backend", "lammps is not installed (pip install -e '.[lammps]' in the granflow "
                                         "checkout: lammps[mpi] and mpi4py)")
    _load_mpi()
    import lammps

    arguments = ["-log", "none", "-screen", "none", "-nocite"]
    communicator, rank = _world()
    instance = lammps.lammps(cmdargs=arguments, comm=communicator) if communicator else lammps.lammps(cmdargs=arguments)
    if not instance.has_package("GRANULAR"):
        instance.close()
        raise ConfigError("run.backend", "this LAMMPS has no GRANULAR package (the PyPI wheel lammps[mpi] has it)")
    return instance, rank


def world_rank():
    """This process's MPI rank (0 when it runs alone)."""
    return _world()[1]


def as_rank_zero(value):
    """``value`` as MPI rank 0 has it, on every rank (``value`` itself when the process runs
    alone): a choice made from a timing, which differs between ranks, then taken by all of them
    (LAMMPS' ranks must make the same calls)."""
    world, _ = _world()
    return world.bcast(value, root=0) if world is not None else value


def _world():
    """(mpi4py's COMM_WORLD, this rank) when the process is one of several MPI ranks, else
    (None, 0)."""
    if importlib.util.find_spec("mpi4py") is None:
        return None, 0
    from mpi4py import MPI

    world = MPI.COMM_WORLD
    return (world, world.Get_rank()) if world.Get_size() > 1 else (None, 0)
