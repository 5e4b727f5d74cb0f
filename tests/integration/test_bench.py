"""granflow bench prints a table of step costs (its figures are not checked: timing is noisy)."""
import pytest

from granflow.cli import main

pytest.importorskip("numba")


def test_bench_prints_a_row_per_size_and_replica_count(capsys):
    assert main(["bench", "--sizes", "40", "--repeats", "1", "--backends", "numba", "--replicas", "1,2"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split() == ["backend", "grains", "replicas", "us/step", "steps/s", "particle-steps/s"]
    rows = [line.split() for line in lines[1:]]
    assert [(row[0], row[1], row[2]) for row in rows] == [("numba", "40", "1"), ("numba", "40", "2")]
    for row in rows:
        micros, rate, particle_rate = float(row[3]), float(row[4]), float(row[5])
        assert micros > 0 and rate == pytest.approx(1e6 / micros, rel=1e-3 + 5e-4 / micros)  # µs has 3 decimals
        assert particle_rate == pytest.approx(rate * 40 * int(row[2]), rel=1e-3)


def test_bench_rejects_a_bad_replica_count(capsys):
    assert main(["bench", "--replicas", "0"]) == 2
    assert "--replicas: expected positive integers" in capsys.readouterr().err
