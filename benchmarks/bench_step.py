"""Print µs per step, steps per second and particle-steps per second of the step loop.

    python benchmarks/bench_step.py [CONFIG] [--sizes 40,1000,10000] [--repeats 5]

Same figures as ``granflow bench``; the published table lives in the issue notes.
"""
import sys

from granflow.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    if args and not args[0].startswith("-"):
        args = ["--config", args[0], *args[1:]]
    sys.exit(main(["bench", *args]))
