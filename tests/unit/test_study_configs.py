"""The low-frequency study's sweep configs (issue 18) keep the study's rules: every point valid,
the frequencies the issue asks for, at least 250 whole base periods measured, replicas for the
error bars, the diagnostics the figures read, and a bed that fits its cell at every point."""
import math

import pytest

from granflow.analysis.sweep import expand, load_sweep
from granflow.geometry import initial_bed
from tests.conftest import CONFIGS

STUDY = sorted((CONFIGS / "studies" / "low_frequency").glob("h*.yaml"))
FREQUENCIES = {15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0}
"""Hz: the issue's list and the high-frequency points of each hypothesis's main variant."""


def test_the_study_has_its_seven_hypotheses():
    assert [path.stem.split("_")[0] for path in STUDY] == [f"h{k}" for k in range(1, 8)]


@pytest.mark.parametrize("path", STUDY, ids=[path.stem for path in STUDY])
def test_every_point_keeps_the_rules(path):
    points = expand(load_sweep(path))
    assert [point.error for point in points if point.error] == []
    variants = {point.variant for point in points}
    for variant in variants:
        configs = [point.config for point in points if point.variant == variant]
        assert {config.driver.frequency for config in configs} >= FREQUENCIES, variant
    for point in points:
        config = point.config
        cycles = config.run.duration * config.driver.frequency
        assert cycles >= 250 and math.isclose(cycles, round(cycles), abs_tol=1e-6), point.name
        assert config.run.replicas >= 2, point.name
        assert {d.name for d in config.diagnostics} >= {"heat_flux", "collision_typing", "flux_estimators"}
        intervals = config.run.duration / config.output.interval
        assert math.isclose(intervals, round(intervals), rel_tol=1e-9), point.name


@pytest.mark.parametrize("path", STUDY, ids=[path.stem for path in STUDY])
def test_every_point_inserts_its_bed(path):
    """The checks that come with insertion (a lid high enough to hold the bed at this stroke)."""
    for point in expand(load_sweep(path)):
        initial_bed(point.config, point.config.run.seed)
