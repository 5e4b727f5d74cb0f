"""granflow bench prints a table of step costs (its figures are not checked: timing is noisy)."""
import subprocess
import sys

import numpy as np
import pytest

from granflow.cli import main
from tests.conftest import CONFIGS

pytest.importorskip("numba")


def test_bench_prints_a_row_per_size_and_replica_count(capsys):
    assert main(["bench", "--sizes", "4e1", "--repeats", "1", "--backends", "numba", "--replicas", "1,2"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split() == ["backend", "grains", "replicas", "threads", "us/step", "steps/s", "particle-steps/s"]
    rows = [line.split() for line in lines[1:]]
    assert [(row[0], row[1], row[2], row[3]) for row in rows] == [("numba", "40", "1", "1"), ("numba", "40", "2", "1")]
    for row in rows:
        micros, rate, particle_rate = float(row[4]), float(row[5]), float(row[6])
        assert micros > 0 and rate == pytest.approx(1e6 / micros, rel=1e-3 + 5e-4 / micros)  # µs has 3 decimals
        assert particle_rate == pytest.approx(rate * 40 * int(row[2]), rel=1e-3)


def test_bench_on_several_threads_prints_the_cores_scaling_before_and_after(capsys):
    """The scaling of granflow.core_scaling's reference loop brackets the table (how far the
    machine's cores gave their throughput while the threads were timed)."""
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba can start one thread here")
    assert main(["bench", "--sizes", "40", "--repeats", "1", "--backends", "numba", "--threads", "1,2"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("cores (before): 2 threads ran") and lines[-1].startswith("cores (after): 2 threads ran")
    assert [line.split()[3] for line in lines[2:-1]] == ["1", "2"]
    for line in (lines[0], lines[-1]):
        assert float(line.split("loop ")[1].split("x")[0]) > 0.0


@pytest.mark.parametrize("count", ["0", "4096", "two"])
def test_the_cores_check_rejects_a_thread_count_it_cannot_start_in_one_line(count):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "granflow.core_scaling", count], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.strip().splitlines() == [done.stderr.strip()] and f"got {count!r}" in done.stderr


@pytest.mark.parametrize("argv, message", [(["--replicas", "0"], "--replicas: expected positive integers"),
                                           (["--sizes", "2.5"], "--sizes: expected comma-separated integers"),
                                           (["--threads", "2"], "--threads: threads are the numba backend's"),
                                           (["--threads", "1,4096", "--backends", "numba"],
                                            "run.threads: 4096 is more than the")])
def test_bench_rejects_bad_counts(capsys, argv, message):
    assert main(["bench", *argv]) == 2
    assert message in capsys.readouterr().err


def test_a_bidisperse_bed_mixes_equal_volumes_in_a_cell_of_the_same_loading():
    from granflow.benchmark import bed_simulation

    simulation = bed_simulation("configs/sheikh2015.yaml", 1000, ["run.backend=numpy"], radius_ratio=2.0)
    small, large = simulation.config.grains.species
    assert (small.count, large.count) == (889, 111) and large.radius == 2 * small.radius
    assert large.mass == 8 * small.mass
    assert simulation.config.cell.radius**2 == pytest.approx(9.0e-3**2 * (889 + 8 * 111) / 40, rel=1e-12)


@pytest.mark.parametrize("extra", [[], ["--radius-ratio", "2"]])
def test_bench_rejects_a_bed_of_several_species(capsys, extra):
    assert main(["bench", "--config", "configs/brazil_nut.yaml", "--sizes", "40", *extra]) == 2
    err = capsys.readouterr().err
    assert "configs/brazil_nut.yaml has 2 species" in err and err.count("\n") == 1


def test_bench_rejects_a_radius_ratio_below_one(capsys):
    assert main(["bench", "--radius-ratio", "0.5"]) == 2
    assert "--radius-ratio: must be a number >= 1" in capsys.readouterr().err


@pytest.mark.parametrize("script, arguments, message", [
    ("kernel_forms.py", ["0"], "kernel_forms.py: usage: kernel_forms.py [SIZES >= 2"),
    ("kernel_forms.py", ["1e3", "2", "configs/granular_gas.yaml"],
     "kernel_forms.py: --config: configs/granular_gas.yaml has a box cell"),
    ("kernel_forms.py", ["1e3", "2", "README.md"], "kernel_forms.py: README.md: line 6"),
    ("thread_gain.py", ["1e5", "two"], "thread_gain.py: usage: thread_gain.py [GRAINS >= 2]"),
    ("thread_gain.py", ["1e5", "0"], "thread_gain.py: usage: thread_gain.py [GRAINS >= 2]"),
    ("thread_gain.py", ["1e3", "2", "configs/granular_gas.yaml"],
     "thread_gain.py: --config: configs/granular_gas.yaml has a box cell"),
    ("thread_gain.py", ["1e3", "2", "no/such.yaml"], "thread_gain.py: usage: thread_gain.py [GRAINS >= 2]"),
    ("thread_gain.py", ["1e3", "2", "configs/sheikh2015.yaml", "extra"],
     "thread_gain.py: usage: thread_gain.py [GRAINS >= 2]"),
])
def test_the_thread_benchmarks_refuse_bad_input_in_one_line(script, arguments, message):
    result = subprocess.run([sys.executable, f"benchmarks/{script}", *arguments], cwd=CONFIGS.parent,
                            capture_output=True, text=True)
    assert result.returncode == 2 and result.stderr.startswith(message) and len(result.stderr.splitlines()) == 1


def printed_ratio(one, two):
    """The ratio of two step costs as thread_gain.py prints it (2 decimals), computed from the
    costs as it prints them (µs, 1 decimal: a relative error of up to 0.05/cost each)."""
    return pytest.approx(one / two, abs=0.005 + one / two * (0.05 / one + 0.05 / two) + 1e-9)


def test_the_thread_gain_benchmark_prints_a_line_per_round_and_the_medians():
    """Each round's timings and cores readings, then the median over every round and over the
    rounds whose readings reach each bar (as many as it counts), then the fastest blocks' ratio."""
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba can start one thread here")
    result = subprocess.run([sys.executable, "benchmarks/thread_gain.py", "300", "2", "configs/sheikh2015.yaml"],
                            cwd=CONFIGS.parent, capture_output=True, text=True)  # the kernels of the test above
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert lines[0].startswith("300 grains of sheikh2015.yaml, blocks of ")
    rounds = [line.split() for line in lines[2:4]]
    assert [row[0] for row in rounds] == ["0", "1"]
    for row in rounds:
        one, two, ratio = float(row[1]), float(row[2]), float(row[3])
        assert ratio == printed_ratio(one, two)
    assert lines[4].startswith("median ratio, every round: ") and lines[4].endswith("(2 rounds)")
    readings = [min(float(row[4]), float(row[5])) for row in rounds]
    for line, bar in zip(lines[5:], (1.3, 1.5, 1.8)):
        kept = sum(reading >= bar for reading in readings)
        assert line.startswith(f"median ratio, rounds with both readings >= {bar}: ") and line.endswith(f"({kept} rounds)")
    fastest = [min(float(row[column]) for row in rounds) for column in (1, 2)]
    shown, ratio = lines[8].rsplit(", ratio ", 1)
    assert shown == f"fastest blocks: 1 thread {fastest[0]:.1f} us, 2 threads {fastest[1]:.1f} us"
    assert float(ratio) == printed_ratio(*fastest)
    assert len(lines) == 9


def test_the_thread_gain_interval_brackets_the_median_from_ten_rounds_on():
    """The bootstrap interval of a median (``thread_gain.interval``): none below ten rounds; from
    ten on, bounds within the ratios that bracket their median, the same for the same ratios."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("thread_gain", CONFIGS.parent / "benchmarks" / "thread_gain.py")
    thread_gain = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(thread_gain)
    ratios = list(np.random.default_rng(4).normal(1.75, 0.3, 40))
    assert thread_gain.interval(ratios[:9]) == ""
    text = thread_gain.interval(ratios)
    assert text.startswith(", 95% interval ") and text == thread_gain.interval(ratios)
    low, high = (float(bound) for bound in text.removeprefix(", 95% interval ").split("-"))
    assert min(ratios) <= low < float(np.median(ratios)) < high <= max(ratios)
