"""Shared fixtures; ``--validation`` runs the long statistical checks marked ``validation``."""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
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
