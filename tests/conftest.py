"""Shared fixtures; ``--validation`` runs the long statistical checks marked ``validation``.

A test that runs the engine takes the ``backend`` fixture and so runs once on each backend (as
HOOMD-blue's tests take its ``device``); ``load_bed`` loads the paper's bed on it. The suite builds no ahead-of-time kernel modules
(``GRANFLOW_AHEAD_OF_TIME=0``, inherited by the runs it starts): each costs about 25 s and only
later runs would use it; ``test_ahead_of_time.py`` turns the builds back on.
"""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
os.environ.setdefault("GRANFLOW_AHEAD_OF_TIME", "0")
PAPER_MASS = 6.74e-6
"""Grain mass of the paper's bed, kg."""
PAPER_STIFFNESS = 1.47e7
"""Hertz stiffness of the paper's bed, N m^-3/2."""


def pytest_addoption(parser):
    parser.addoption("--validation", action="store_true", default=False,
                     help="also run the long statistical checks (marked validation)")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--validation"):
        return
    skip = pytest.mark.skip(reason="long validation check: run with --validation")
    for item in items:
        if "validation" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def paper_config_path():
    return CONFIGS / "sheikh2015.yaml"


@pytest.fixture
def load_paper():
    """load_config of the paper's bed with overrides (``"key=value"`` strings)."""
    from granflow.config import load_config

    return lambda *overrides: load_config(CONFIGS / "sheikh2015.yaml", list(overrides))


BACKENDS = ("numba", "numpy")


@pytest.fixture(params=BACKENDS)
def backend(request):
    """The step backend the test runs on: each test that takes this fixture runs on both (the
    compiled one is skipped where numba is not installed)."""
    if request.param == "numba":
        pytest.importorskip("numba")
    return request.param


@pytest.fixture
def load_bed(backend):
    """load_config of the paper's bed on the test's ``backend``, with overrides."""
    from granflow.config import load_config

    return lambda *overrides: load_config(CONFIGS / "sheikh2015.yaml", [f"run.backend={backend}", *overrides])
