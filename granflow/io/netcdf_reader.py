"""Reading granflow's netCDF files back as result variables (``granflow.variable.Variable``):
the netCDF writer's ``read_dataset``, kept apart from the writing so that modules the writer
uses (``granflow.io.result_files``) can read files too."""
import netCDF4

from granflow.errors import InputError
from granflow.io.netcdf_lock import LOCK
from granflow.variable import Variable


def read_dataset(path, names=None):
    """(global attributes, {name: Variable}) of the netCDF file ``path``, with each of ``names``
    that it holds (None: every variable): values as numpy arrays, masked where missing (text as
    str), with their units, long_name, dimensions and other attributes. An InputError if
    ``path`` is not a readable netCDF file."""
    with LOCK:
        return _read(path, names)


def _read(path, names):
    try:
        ds = netCDF4.Dataset(path)
    except OSError as exc:
        raise InputError(f"{path}: not a readable netCDF file ({exc.strerror or exc})") from None
    with ds:
        chosen = list(ds.variables) if names is None else [name for name in names if name in ds.variables]
        variables = {}
        for name in chosen:
            source = ds[name]
            extra = {key: source.getncattr(key) for key in source.ncattrs() if key not in _OWN_ATTRIBUTES}
            variables[name] = Variable(source[...], getattr(source, "units", ""), getattr(source, "long_name", ""),
                                       source.dimensions, extra)
        return {key: ds.getncattr(key) for key in ds.ncattrs()}, variables


_OWN_ATTRIBUTES = ("units", "long_name", "_FillValue")
"""Variable attributes that ``read_dataset`` does not repeat in ``Variable.attributes``."""
