"""The compiled backend: the numba step kernel, specialised to a run's contact laws.

For each combination of laws (per pair type one, or several for species pairs of different laws:
``granflow.kernels.species_variants``) a small module is generated (a header binding the laws'
functions and the shared contact geometry, then the fragments of ``granflow.kernels.template``)
under the kernel cache directory (``$GRANFLOW_CACHE_DIR``, default ``~/.cache/granflow/kernels``) and
imported; numba caches its machine code next to it, so only the first run with a new
combination of laws compiles.

What the two backends share and what they mirror. Shared, one definition called by both: the
contact laws (``normal_force``, ``elastic_energy``), the contact geometry of side wall and base
and the damping power (``granflow.kernels.contact_geometry``), the pair-list rule (cutoff and
rebuild threshold of ``granflow.geometry.NeighbourList``), the per-grain wall reach, the base
motion (the driver's ``motion`` at ``granflow.timestep.step_end_times``) and the episode log's
arrays (``granflow.kernels.records.EpisodeLog``). Mirrored, because numpy needs whole-array
operations where the kernel needs allocation-free loops over elements: the pair search (scipy's
cKDTree against a cell list; both give the sorted pairs), the pair geometry (``np.einsum``'s
summation order for the approach rate is numpy's, not the kernel's), the per-grain force sums (np.bincount
in pair order against "plus"/"minus" sums in pair order), the episode log's update
(``BaseContactLog.record`` against ``log_touch``/``log_end``) and the integrators' updates
(``granflow.integrate`` against the fused loops of ``template/stepping.py``, which perform the
same operations in the same order per element). ``tests/integration/test_backends.py`` guards
the mirrored parts: both backends give the same trajectories to rounding.
"""
import hashlib
import importlib.util
import sys
from pathlib import Path

import attrs
import numpy as np

from granflow.cache import cache_dir, write_atomically
from granflow.contact import slider
from granflow.contact.friction import ContactFriction
from granflow.kernels import contact_geometry, records
from granflow.kernels.kernel_header import PAIR_TYPES, TEMPLATE, kernel_header
from granflow.kernels.records import (EVALUATION, PAIR_VALUES, Accumulators, BaseMotion, CellList, Constants,
                                      EpisodeLog, Grains, Laws, PairIndex, PairList, PreviousPairs, Scratch)
from granflow.kernels.species_variants import friction_tables, friction_variants, history_columns, law_table, law_variants
from granflow.kernels.template import FRAGMENTS
from granflow.timestep import step_end_times

SURFACE_HISTORIES = ("wall_history", "base_history", "lid_history", "wall_held", "base_held", "lid_held")
"""The ``Grains`` fields of the wall contacts' histories (an evaluation that must not advance
them works on copies)."""
BLOCKS_PER_THREAD = 4
"""Blocks per thread of the threaded kernel's passes over the grains and of its pair search (a slow
thread holds up less)."""
CHUNK_STEPS = 1 << 13
"""Steps per kernel call (base motion is tabulated per chunk)."""
def numba_available():
    """Whether numba can be imported."""
    return importlib.util.find_spec("numba") is not None


def pair_capacity(count, radius, cutoff, max_overlap):
    """An upper bound on the pairs closer than ``cutoff`` among ``count`` equal spheres of
    ``radius`` that overlap by less than ``max_overlap`` radii (a volume argument: each grain's
    neighbours fit in the sphere of radius cutoff + r)."""
    per_grain = ((cutoff + radius) / (radius * (1.0 - max_overlap))) ** 3
    return int(count * per_grain / 2) + count + 16


def cell_list(grains, replicas, capacity, blocks):
    """The pair search's ``CellList`` scratch for ``grains`` grains (all replicas), ``replicas``
    replicas, a pair list of ``capacity`` pairs and ``blocks`` ranges of the search (one in the
    single-thread kernel)."""
    n = grains
    return CellList(np.empty(8 * n + 512 * replicas, dtype=np.int64), np.empty(2 * n, dtype=np.int64),
                    np.empty(capacity, dtype=np.int32), np.empty(n, dtype=np.int64), np.zeros(n + 1, dtype=np.int64),
                    np.zeros(blocks, dtype=np.int64), np.empty(6), np.empty(3, dtype=np.int64), np.empty(4 * n))


def kernel_variants(config):
    """What ``kernel_source`` takes for ``config``: per pair type, its law classes and its
    ``ContactFriction`` variants (``granflow.kernels.species_variants``; none and a frictionless
    one for a surface the cell does not have), and the cell (its walls, its periods)."""
    walls = config.cell.walls(config.driver.stroke)
    tables = [config.pair_models[pair].contacts if pair in config.pair_types else () for _, pair in PAIR_TYPES]
    return ([law_variants(table)[0] if table else () for table in tables],
            [friction_variants(table)[0] if table else (ContactFriction(),) for table in tables],
            (walls, config.cell.periods))


def kernel_source(law_classes, frictions, cell, parallel=False):
    """The generated kernel module's source for these law classes (per pair type, in
    ``PAIR_TYPES`` order: a tuple of classes, one per law variant of its species pairs; empty
    for a surface the cell does not have), the pair types' ``ContactFriction`` variants (a tuple
    each) and the ``cell`` (walls, periods), and its digest (which names the module and its
    compiled copies; it covers every law, sub-model and wall primitive class's functions and
    the modules the kernel imports compiled code and constants from, too); ``parallel``: the
    threaded kernel (``kernel_header``)."""
    source = kernel_header(law_classes, frictions, cell, parallel) + "".join("\n\n" + (TEMPLATE / name).read_text(encoding="utf-8")
                                                       for name in FRAGMENTS)
    imported = "".join(Path(module.__file__).read_text(encoding="utf-8")
                       for module in (contact_geometry, records, slider))
    return source, hashlib.sha256((source + imported).encode()).hexdigest()[:16]


def load_kernels(source, digest):
    """The generated kernel module (JIT-compiled by numba on first use) of ``kernel_source``.

    For a threaded module it starts numba's threads before any of its functions runs. A function
    that numba loads from its cache starts them itself only if its threaded callees were compiled
    in the process that compiled it; where they had come from the cache there, its cached copy
    does not, and its threaded loops call a null address (numba issue 8578;
    ``tests/integration/test_kernel_cache.py``)."""
    path = cache_dir("kernels") / f"granflow_kernel_{digest}.py"
    if not path.exists():
        write_atomically(path, source)  # concurrent runs never import a half-written file
    if path.stem in sys.modules:
        return sys.modules[path.stem]
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module  # numba's cache refers to the module by name
    spec.loader.exec_module(module)
    if module.PARALLEL:
        import numba

        numba.get_num_threads()  # starts the threads (numba's _launch_threads), once per process
    return module


class NumbaStepper:
    """Advances a Simulation with the compiled kernel; the same contract as ``NumpyStepper``.

    It owns every buffer the kernel uses (the kernel allocates nothing), grouped in the records
    of ``granflow.kernels.records``, and hands the kernel flat (3N) views of the state's (N, 3)
    arrays."""

    measures_dissipation = True
    writes_output = True

    def __init__(self, simulation, kernels, threads=1):
        s = simulation
        self.simulation = s
        self.kernels = kernels
        self.threads = threads
        """Threads of the kernel (``granflow.kernels.threads``); more than one: the threaded kernel."""
        config, n, replicas = s.config, s.state.count, s.replicas
        tables = [config.pair_models[pair].contacts if pair in config.pair_types else () for _, pair in PAIR_TYPES]
        self.laws = Laws(*(law_table(table) if table else np.zeros((1, 0)) for table in tables),
                         *(friction_tables(table) if table else (np.zeros((1, 0)),) * 2 for table in tables))
        columns = [history_columns(friction_variants(table)[0]) if table else 0 for table in tables]
        neighbours = s.forces.neighbours  # the same pair-list rule as the numpy backend
        cutoff = neighbours.reach + neighbours.skin
        self.constants = Constants(dt=s.dt, gravity=config.run.gravity, walls=_wall_table(s.walls),
                                   max_overlap=config.run.max_overlap, cutoff=cutoff, skin=neighbours.skin,
                                   axis_limit2=neighbours.axis_limit2, species=len(config.grains.species),
                                   period=np.array(config.cell.periods, dtype=float),
                                   origin=np.array(config.cell.origin, dtype=float),
                                   fall=np.array([[0.0, 0.0, 0.0 - config.run.gravity] * records.FALL_GRAINS,
                                                  [0.0] * 3 * records.FALL_GRAINS]))
        state = s.state
        inverse_inertia = 1.0 / state.inertia if state.rotating else np.empty(0)
        slots = [sum(wall.pair == pair for wall in s.walls) * n for _, pair in PAIR_TYPES[1:]]
        self.grains = Grains(_flat(state.coordinates), _flat(state.rates), state.radius,
                             s.replica_of.astype(np.int64), state.species.astype(np.int64), s.forces.inverse_mass,
                             inverse_inertia, *(np.zeros((rows, width)) for rows, width in zip(slots, columns[1:])),
                             *(np.zeros(rows, dtype=np.uint8) for rows in slots))
        capacity = pair_capacity(n, float(state.radius.min()), cutoff, config.run.max_overlap)
        blocks = BLOCKS_PER_THREAD * threads if threads > 1 else 1
        cells = cell_list(n, replicas, capacity, blocks)
        kept = capacity if columns[0] else 0  # the previous pairs are kept only for their histories
        previous = PreviousPairs(np.empty(kept, dtype=np.int64), np.empty(kept, dtype=np.int64),
                                 np.zeros((kept, columns[0])), np.zeros(kept, dtype=np.uint8))
        threaded = capacity if threads > 1 else 0  # the threaded kernel's per-pair rows and their index
        index = PairIndex(np.zeros(n + 1 if threaded else 0, dtype=np.int64),
                          np.zeros(n + 1 if threaded else 0, dtype=np.int64), np.zeros(threaded, dtype=np.int64))
        self.pairs = PairList(first=np.empty(capacity, dtype=np.int64), second=np.empty(capacity, dtype=np.int64),
                              counts=np.array([-1, 0], dtype=np.int64), reference=np.zeros(3 * n), cells=cells,
                              history=np.zeros((capacity, columns[0])), held=np.zeros(capacity, dtype=np.uint8),
                              previous=previous, index=index)
        split = records.SPLIT_COLUMNS
        self.totals = Accumulators(sums=np.zeros((replicas, records.SUM_SPLIT + split)), out=np.zeros(4),
                                   per_replica=np.zeros((replicas, records.POWER_SPLIT + split)))
        width = len(self.grains.position)
        threaded_blocks = blocks if threaded else 0
        self.scratch = Scratch(velocity=np.empty(width), acceleration=np.empty(width), plus=np.zeros(3 * n),
                               minus=np.zeros(3 * n), near=np.empty(n, dtype=np.bool_),
                               torque=np.zeros(3 * n if state.rotating else 0),
                               pair_code=np.zeros(threaded, dtype=np.uint8),
                               pair_values=np.zeros((threaded, PAIR_VALUES)),
                               contact_pairs=np.zeros(threaded, dtype=np.int64),
                               contact_counts=np.zeros(threaded_blocks, dtype=np.int64),
                               moved=np.zeros(blocks, dtype=np.int64), near_grains=np.zeros(n, dtype=np.int64),
                               near_counts=np.zeros(blocks, dtype=np.int64),
                               forced=np.zeros(n if threaded else 0, dtype=np.uint8),
                               forced_grains=np.zeros(n if threaded else 0, dtype=np.int64),
                               forced_counts=np.zeros(threaded_blocks, dtype=np.int64),
                               stash=np.zeros((n // records.STASH_SHARE, 12 if state.rotating else 6)))
        # plus, minus and torque: zero between calls
        z_b, u_b, _ = s.driver.motion(0.0)
        self.base_position, self.base_velocity = float(z_b), float(u_b)  # until the first step

    @property
    def elastic_energy(self):
        """Elastic energy (J) per replica at the last force evaluation, shape (R,)."""
        return self.totals.per_replica[:, records.ELASTIC].copy()

    @property
    def neighbour_builds(self):
        return int(self.pairs.counts[1])

    def accelerations(self, x, v, t):
        """Accelerations (m/s², (N, 3)) at positions x (m), velocities v (m/s) and time t (s),
        from the compiled kernel (the integrators' start; the episode log is left unchanged)."""
        s = self.simulation
        z_b, u_b, _ = s.driver.motion(t)
        a = np.empty(len(self.grains.position))
        grains = self.grains._replace(position=_flat(np.ascontiguousarray(x, dtype=float)),
                                      velocity=_flat(np.ascontiguousarray(v, dtype=float)),
                                      **{name: getattr(self.grains, name).copy() for name in SURFACE_HISTORIES})
        log = EpisodeLog(*(array.copy() for array in s.base_log.buffers))
        pairs = self.pairs if not s.state.rotating else _copy_pairs(self.pairs)  # histories do not advance
        self._use_threads()
        at = BaseMotion(*(np.array([value], dtype=float) for value in (t, z_b, u_b)))
        if not self.kernels.run_verlet(EVALUATION, at, grains, a, self.laws, self.constants, pairs, self.totals, log,
                                       self.scratch):
            self._fail_pairs()
        return a.reshape(-1, 3)

    def warm_up(self):
        """Compile (or load from the cache) the kernels this run calls, by starting a copy of the
        integrator and calling its step loop on no steps, so that a law numba cannot type fails
        here, before the run, not inside it."""
        s = self.simulation
        counts = self.pairs.counts.copy()
        probe = attrs.evolve(s.integrator)
        probe.start(s.state.coordinates.copy(), s.state.rates.copy(), 0.0, s.dt, self.accelerations)
        self.pairs.counts[:] = counts  # the pair list is built again at the start, as if never touched
        nothing = np.empty(0)
        self._run(0, BaseMotion(nothing, nothing, nothing), probe)

    def advance(self, steps):
        s = self.simulation
        done = 0
        while done < steps:
            chunk = min(CHUNK_STEPS, steps - done)
            times = step_end_times(s.step_count, chunk, s.dt)
            z_b, u_b, _ = s.driver.motion(times)
            motion = BaseMotion(times, np.ascontiguousarray(z_b, dtype=float), np.ascontiguousarray(u_b, dtype=float))
            self.totals.sums[:] = 0.0
            taken = self._run(chunk, motion, s.integrator)
            s.base_work += self.totals.sums[:, records.WORK]
            s.lid_work += self.totals.sums[:, records.LID_WORK]
            s.dissipated += self.totals.sums[:, records.DISSIPATED]
            s.losses += self.totals.sums[:, records.SUM_SPLIT:].reshape(s.losses.shape)
            s.step_count += taken
            done += taken
            if taken:
                self.base_position, self.base_velocity = float(motion.position[taken - 1]), float(
                    motion.velocity[taken - 1])
            if s.base_log.nearly_full():
                s.base_log.spill()
            if self.pairs.counts[0] < 0:
                self._fail_pairs()
            worst = self.totals.out[records.OUT_WORST]
            if not worst <= s.config.run.max_overlap:
                s.fail_overlap(float(worst), self._describe_worst())
        s.state.t = s.step_count * s.dt

    def _run(self, chunk, motion, integrator):
        """Run ``integrator``'s compiled step loop (``Integrator.kernel``) for ``chunk`` steps on
        its ``kernel_state()``."""
        self._use_threads()
        history = integrator.kernel_state()
        if integrator.kernel == "verlet":
            run, history = self.kernels.run_verlet, _flat(history)
        else:
            run, history = self.kernels.run_gear, history._replace(scaled=_flat(history.scaled, len(history.scaled)))
        return run(chunk, motion, self.grains, history, self.laws, self.constants, self.pairs, self.totals,
                   self.simulation.base_log.buffers, self.scratch)

    def _use_threads(self):
        """Give the threaded kernel its threads (numba's count is per calling thread)."""
        if self.threads > 1:
            import numba

            numba.set_num_threads(self.threads)

    def _fail_pairs(self):
        self.simulation.fail(f"{-self.pairs.counts[0]} candidate pairs exceed the geometric bound "
                             f"{len(self.pairs.first)}")

    def checkpoint(self):
        """The pair list with its contact histories, the wall and base histories, counters and
        the last force evaluation's results, for checkpoints."""
        pairs = max(0, int(self.pairs.counts[0]))
        return {"first": self.pairs.first[:pairs].copy(), "second": self.pairs.second[:pairs].copy(),
                "history": self.pairs.history[:pairs].copy(), "wall_history": self.grains.wall_history.copy(),
                "base_history": self.grains.base_history.copy(), "lid_history": self.grains.lid_history.copy(),
                "reference": self.pairs.reference.copy(), "counts": self.pairs.counts.copy(),
                "out": self.totals.out.copy(), "per_replica": self.totals.per_replica.copy(),
                "base": (self.base_position, self.base_velocity)}

    def restore(self, state):
        """Reload a state from ``checkpoint()`` (the ``held`` flags are those of the nonzero rows)."""
        pairs = len(state["first"])
        self.pairs.first[:pairs], self.pairs.second[:pairs] = state["first"], state["second"]
        for rows, held, saved in ((self.pairs.history[:pairs], self.pairs.held[:pairs], state["history"]),
                                  (self.grains.wall_history, self.grains.wall_held, state["wall_history"]),
                                  (self.grains.base_history, self.grains.base_held, state["base_history"]),
                                  (self.grains.lid_history, self.grains.lid_held, state["lid_history"])):
            rows[:] = saved
            held[:] = saved.any(axis=1)
        self.pairs.reference[:] = state["reference"]
        self.pairs.counts[:] = state["counts"]
        if self.threads > 1 and self.pairs.counts[0] >= 0:  # the index is not checkpointed: it follows the pairs
            self.kernels.index_pairs(self.pairs)
        self.totals.out[:] = state["out"]
        self.totals.per_replica[:] = state["per_replica"]
        self.base_position, self.base_velocity = state["base"]

    def _describe_worst(self):
        out = self.totals.out
        kind, a, b = int(out[records.OUT_KIND]), int(out[records.OUT_A]), int(out[records.OUT_B])
        return f"grains {a} and {b}" if kind == 0 else f"grain {a} and {self.simulation.walls[kind - 1].name}"


def _copy_pairs(pairs):
    """A copy of a ``PairList`` to evaluate on without advancing its histories (its cell-list
    scratch is shared)."""
    previous = PreviousPairs(*(array.copy() for array in pairs.previous))
    return pairs._replace(first=pairs.first.copy(), second=pairs.second.copy(), counts=pairs.counts.copy(),
                          reference=pairs.reference.copy(), history=pairs.history.copy(), held=pairs.held.copy(),
                          previous=previous, index=PairIndex(*(array.copy() for array in pairs.index)))


def _wall_table(walls):
    """The walls' parameters, one row per wall (zero-padded to the widest), shape (walls, columns)."""
    width = max((len(wall.parameters) for wall in walls), default=0)
    table = np.zeros((len(walls), width))
    for k, wall in enumerate(walls):
        table[k, :len(wall.parameters)] = wall.parameters
    return table


def _flat(array, rows=None):
    """A flat view of a C-contiguous array, or ``rows`` flat rows (the kernel writes through it)."""
    flat = array.reshape(-1) if rows is None else array.reshape(rows, -1)
    if not np.shares_memory(flat, array):
        raise ValueError("the kernel needs C-contiguous state arrays")
    return flat
