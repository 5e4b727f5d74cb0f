"""The second thread's gain on a large bed, with the machine's cores read beside every timing.

usage: python3 benchmarks/thread_gain.py [GRAINS] [ROUNDS] [CONFIG]
       (default 1e5 grains, 30 rounds, configs/sheikh2015_friction.yaml)

On a shared virtual machine the second core comes and goes in spells of tens of seconds
(``granflow.core_scaling``), and a thread count timed in a spell without it measures the host.
This script times the same settled bed of ``granflow bench``'s kind
(``granflow.benchmark.settled_beds``) on one and on two threads in rounds; each round reads the
cores (``core_scaling`` with one timing of each count, about 30 ms), times a block of about
0.4 s of steps on each thread count (their order alternating from round to round) and reads the
cores again. It prints one line per round (µs per step, the ratio and the two readings), then
the median ratio over every round and, for each bar of ``BARS``, over the rounds whose two
readings were both at least the bar (the second core there that much of the round), with their
counts and, from ``INTERVAL_FROM`` rounds on, the 95% bootstrap interval of that median
(``scipy.stats.bootstrap``, percentile method, a fixed seed), and last the ratio of the fastest
block of each thread count, whichever rounds they fell in: another process can only slow a block
down, so each count's fastest block estimates its speed on free cores (as ``timeit`` takes the
fastest of its repeats), provided the run caught a calm spell for both counts.
"""
import statistics
import sys
from pathlib import Path

import numpy as np
from scipy.stats import bootstrap

from granflow.benchmark import settled_beds, step_cost
from granflow.cli import closed_pipe_status
from granflow.core_scaling import core_scaling
from granflow.errors import InputError

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "sheikh2015_friction.yaml"
BLOCK = 0.4
"""Seconds per timed block."""
BARS = (1.3, 1.5, 1.8)
"""Cores readings from which the rounds are summarised apart (1.8: the cores nearly free)."""
INTERVAL_FROM = 10
"""Rounds from which a median's bootstrap interval is printed."""


def arguments(argv):
    """(grains, rounds, config) from the command line; one line and exit 2 if they are bad."""
    try:
        grains = int(float(argv[0])) if len(argv) > 0 else 100_000
        rounds = int(argv[1]) if len(argv) > 1 else 30
    except ValueError:
        grains = rounds = 0
    config = Path(argv[2]) if len(argv) > 2 else CONFIG
    if grains < 2 or rounds < 1 or not config.is_file() or len(argv) > 3:
        print(f"thread_gain.py: usage: thread_gain.py [GRAINS >= 2] [ROUNDS >= 1] [CONFIG file], got {argv}",
              file=sys.stderr)
        sys.exit(2)
    return grains, rounds, config


def interval(ratios):
    """", 95% interval LOW-HIGH" of the median of ``ratios`` (bootstrap), or "" for fewer than
    ``INTERVAL_FROM``."""
    if len(ratios) < INTERVAL_FROM:
        return ""
    bounds = bootstrap((np.array(ratios),), np.median, method="percentile",
                       random_state=np.random.default_rng(0)).confidence_interval
    return f", 95% interval {bounds.low:.2f}-{bounds.high:.2f}"


def main(argv):
    grains, rounds, config = arguments(argv)
    try:
        beds, steps = settled_beds(config, grains, (1, 2), ["run.backend=numba"], budget=BLOCK, blocks=1)
    except InputError as exc:  # a config the benchmark cannot widen, or not a valid one
        print(f"thread_gain.py: {exc}", file=sys.stderr)
        sys.exit(2)
    print(f"{grains} grains of {config.name}, blocks of {steps} steps")
    print(f"{'round':>5} {'1 thread us':>11} {'2 threads us':>12} {'ratio':>6} {'cores before':>12} {'after':>6}")
    ratios, readings, fastest = [], [], [float("inf"), float("inf")]
    for round_ in range(rounds):
        before = core_scaling(2, rounds=1)
        cost = {}
        for index in ((0, 1) if round_ % 2 == 0 else (1, 0)):
            cost[index] = step_cost(beds[index], steps, 1, started=True)
            fastest[index] = min(fastest[index], cost[index])
        after = core_scaling(2, rounds=1)
        ratios.append(cost[0] / cost[1])
        readings.append(round(min(before, after), 2))  # as printed
        print(f"{round_:>5} {cost[0] * 1e6:>11.1f} {cost[1] * 1e6:>12.1f} {ratios[-1]:>6.2f} {before:>12.2f} "
              f"{after:>6.2f}", flush=True)
    print(f"median ratio, every round: {statistics.median(ratios):.2f}{interval(ratios)} ({len(ratios)} rounds)")
    for bar in BARS:
        kept = [ratio for ratio, reading in zip(ratios, readings) if reading >= bar]
        median = f"{statistics.median(kept):.2f}" if kept else "-"
        print(f"median ratio, rounds with both readings >= {bar}: {median}{interval(kept)} ({len(kept)} rounds)")
    print(f"fastest blocks: 1 thread {fastest[0] * 1e6:.1f} us, 2 threads {fastest[1] * 1e6:.1f} us, "
          f"ratio {fastest[0] / fastest[1]:.2f}")


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except BrokenPipeError:  # the reader closed the pipe (`... | head -3`): end quietly
        sys.exit(closed_pipe_status())
