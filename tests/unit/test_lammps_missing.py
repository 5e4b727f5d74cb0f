"""Without LAMMPS installed, ``run.backend: lammps`` is one line naming the key and the install
(the backend's own tests, tests/integration/test_lammps_backend.py, need LAMMPS)."""
from granflow.lammps import library
from tests.conftest import CONFIGS
from tests.unit.test_config import cli_error


def test_a_missing_lammps_is_one_line(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(library, "lammps_available", lambda: False)
    line = cli_error(capsys, "run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(tmp_path / "run.nc"),
                     "--set", "run.backend=lammps", "--set", "output.checkpoint_interval=null",
                     "--set", "diagnostics=[{type: heat_flux}]")
    assert line == "granflow: error: run.backend: lammps is not installed (pip install -e '.[lammps]' in the " \
                   "granflow checkout: lammps[mpi] and mpi4py)"
    assert not (tmp_path / "run.nc").exists()
