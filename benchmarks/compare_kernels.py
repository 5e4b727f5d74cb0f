"""In-process A/B of two compiled step kernels on the same bed: µs per step, alternating blocks.

    python benchmarks/compare_kernels.py OLD_KERNEL.py [--grains 40] [--blocks 12] [--config CONFIG]

OLD_KERNEL.py is a generated kernel module (``~/.cache/granflow/kernels/granflow_kernel_*.py``)
of another version of granflow, e.g. one made by running that version from a ``git worktree``
with ``GRANFLOW_CACHE_DIR`` pointing elsewhere. Both kernels advance one Simulation's records in
turn (the kernels read record fields by name, so an older kernel takes the newer records), so a
machine's speed changes between processes do not enter the ratio; the time is the process's CPU
time, so that other processes on a shared machine do not enter it either. Prints the median and
best µs per step of each and the median of the per-block ratios new/old.
"""
import argparse
import importlib.util
import math
import sys
import time

import numpy as np

from granflow.config import load_config
from granflow.kernels.records import BaseMotion
from granflow.simulation import Simulation
from granflow.timestep import step_end_times


def load_module(path):
    """Import a generated kernel module from its file."""
    name = path.rsplit("/", 1)[-1].removesuffix(".py")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def block(simulation, kernels, steps):
    """µs per step of ``steps`` velocity-Verlet steps of ``kernels`` on the simulation's records."""
    s, stepper = simulation, simulation.stepper
    times = step_end_times(s.step_count, steps, s.dt)
    z, u, _ = s.driver.motion(times)
    motion = BaseMotion(times, np.ascontiguousarray(z), np.ascontiguousarray(u))
    start = time.process_time()
    done = kernels.run_verlet(steps, motion, stepper.grains, s.integrator.kernel_state().reshape(-1), stepper.laws,
                              stepper.constants, stepper.pairs, stepper.totals, s.base_log.buffers, stepper.scratch)
    elapsed = time.process_time() - start
    s.step_count += done
    if s.base_log.nearly_full():
        s.base_log.spill()
    return elapsed / done * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", help="the other version's generated kernel module (.py)")
    parser.add_argument("--grains", type=int, default=40)
    parser.add_argument("--blocks", type=int, default=12)
    parser.add_argument("--config", default="configs/sheikh2015.yaml")
    args = parser.parse_args()
    overrides = ["run.backend=numba", f"grains.count={args.grains}", "diagnostics=[]",
                 f"cell.radius={9e-3 * math.sqrt(args.grains / 40):.6g}"]  # the paper's grains per area
    simulation = Simulation(load_config(args.config, overrides))
    simulation.start_integrator()
    simulation.advance(20_000)  # into the bed's contacts
    kernels = {"old": load_module(args.old), "new": simulation.stepper.kernels}
    steps = max(200, 800_000 // args.grains)
    times = {name: [] for name in kernels}
    for _ in range(args.blocks):
        for name, module in kernels.items():
            times[name].append(block(simulation, module, steps))
    for name, values in times.items():
        print(f"{args.grains} grains, {name}: median {np.median(values):.3f} µs/step, best {min(values):.3f}")
    print(f"new/old, median of per-block ratios: {np.median(np.divide(times['new'], times['old'])):.3f}")


if __name__ == "__main__":
    main()
