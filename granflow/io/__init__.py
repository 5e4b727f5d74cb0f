"""Output writers (components): netCDF."""
from granflow.io.base import Writer
from granflow.io.netcdf import NetcdfWriter

BUILTIN_WRITERS = (NetcdfWriter,)

__all__ = ["Writer", "NetcdfWriter", "BUILTIN_WRITERS"]
