"""The named records the step kernels take: groups of buffers, one record per role.

Both backends build them from the same state (``NumbaStepper`` hands them to the compiled
kernel; the numpy reference shares the episode log's record). They are named tuples of numpy
arrays and numbers, which numba passes into nopython code without reference counting and
whose fields it resolves at compile time, so a kernel reads ``grains.radius`` at no cost. A
later capability adds a field to a record, not positional arguments at every call site.

Per-grain vectors are flat arrays of 3N values (grain-major: x0 y0 z0 x1 ..., the memory of an
(N, 3) C array).
"""
from collections import namedtuple

Grains = namedtuple("Grains", "position velocity radius replica species inverse_mass inverse_inertia "
                               "wall_history base_history lid_history wall_held base_held lid_held")
"""Per-grain state: positions (m, unwrapped in a periodic cell) and velocities (m/s), flat 3N,
or 6N when the grains rotate (then followed by ∫ω dt (rad) and the angular velocities (rad/s));
radii (m), replica and species indices, 1/m (1/kg) and 1/I (1/(kg m²); empty without
rotation), each (N,); per surface pair type (grain_wall, grain_base, grain_lid) the history rows
(``granflow.contact.friction``) of each grain's contact with each wall of that type — row
s N + i for grain i and the type's s-th wall in the cell's order — (walls × N, columns), and
whether each of those rows may be nonzero (``held``: 1 from a contact update until the row is
released; (walls × N,) uint8)."""

Constants = namedtuple("Constants", "dt gravity walls max_overlap cutoff skin axis_limit2 species period origin "
                                     "fall")
"""Run constants: time step (s), gravity (m/s², down), the walls' parameter table (one row per
wall of the cell, in its order), the overlap bound (share of a radius that stops the run), the
pair-list cutoff (m: the largest pair's reach 2 r_max + skin; each pair's own is r_i + r_j +
skin), the skin (m), the squared per-axis displacement (m²) that triggers a pair-list rebuild,
the number of species S, the cell's period (m, 0: not periodic) and periodic box origin (m)
per axis, (3,) each, and the accelerations of free fall, (2, 3 ``FALL_GRAINS``): the linear
(0, 0, 0 − gravity) (m/s²) and the angular (0, 0, 0) (rad/s²) of that many grains in a row, as
``free_fall`` writes them (the template's ``kick_drift_grains`` reads them instead of the
acceleration array)."""

FALL_GRAINS = 16
"""Grains in a row of ``Constants.fall``: the length of the free-fall pass's vectorised runs."""

Laws = namedtuple("Laws", "grain_grain grain_wall grain_base grain_lid grain_grain_sliders grain_wall_sliders "
                           "grain_base_sliders grain_lid_sliders")
"""Each pair type's contact-law parameter table, (species pairs, parameters) in the law's
parameter order, then each pair type's (tangential, rolling) sub-model parameter tables (no
columns when absent; one empty row for a pair type the cell does not have). A grain–grain
contact of species a, b reads row a S + b; a grain of species a against a wall, row a (``granflow.config.contacts.PairModels.table``)."""

BaseMotion = namedtuple("BaseMotion", "times position velocity")
"""The base at the end of each step of a kernel call: times (s), height z_b (m), velocity u_b (m/s)."""
EVALUATION = -1
"""``run_verlet``'s ``steps`` for one force evaluation and no step (at the ``BaseMotion``'s first
entry)."""

CellList = namedtuple("CellList", "start order found run_start pair_start block_used bounds dims sorted_x")
"""Scratch of the cell-list pair search: where each cell's grains start among the grains
sorted by cell (cells + 1), the sorted grains' indices (then scratch: 2N), each grain's partners
as runs (int32, the pair capacity), where each grain's run starts (N), each grain's count of
partners, then where its pairs start in the list (N + 1), the entries each range of the
threaded search used (one per block; one in the single-thread kernel), lowest coordinate and
extent per axis (m), cells per axis, and the sorted grains' positions and radii (m; x y z r per
grain, 4N)."""

PairList = namedtuple("PairList", "first second counts reference cells history held previous index")
"""The Verlet pair list: sorted (i < j) candidate pairs, ``counts`` = [pairs (−1: build
needed, < −1: −(pairs needed) when the arrays overflowed), builds], the positions at the last
build (flat 3N, m), the search's ``CellList``, each pair's history row (capacity × columns;
no columns without grain–grain sub-models), whether each row may be nonzero (``held``, uint8,
as ``Grains.wall_held``), a ``PreviousPairs`` to carry them through a rebuild and the
``PairIndex`` the threaded kernel sums each grain's pairs by."""

PairIndex = namedtuple("PairIndex", "first_start second_start by_second")
"""Each grain's pairs, for the threaded kernel's per-grain sums in pair order: grain g's pairs as
the first grain are ``first_start[g]`` to ``first_start[g + 1]``, as the second grain
``by_second[second_start[g]:second_start[g + 1]]`` (pair indices, increasing); (N + 1,), (N +
1,), (capacity,) int64, rebuilt with the list (empty in the single-thread kernel)."""

PreviousPairs = namedtuple("PreviousPairs", "first second history held")
"""The pair list before a rebuild (same capacities as the ``PairList``; empty without
grain–grain sub-models)."""

Accumulators = namedtuple("Accumulators", "sums out per_replica")
"""What the kernel adds up: ``sums`` (R, 3 + 12) [base work (J), dissipated energy (J), the work
of a lid moving with the base (J), then the dissipated energy split (J) by pair type and
mechanism] of the steps of a call, per replica; ``out`` (4,) the largest overlap / radius, its
contact's kind (0 pair, 1 + k wall k of the cell, −1 none) and its grains a, b (−1: none);
``per_replica`` (R, 4 + 12) the last force evaluation's [dissipation power (W), elastic energy
(J), total base force (N), total vertical force of a moving lid (N), then the dissipation power
split (W)]. The split's column for pair type k (0 grain–grain, 1 grain–wall, 2 grain–base, 3
grain–lid) and mechanism m (0 normal damping, 1 tangential, 2 rolling) is 3 k + m after the
first columns."""

EpisodeLog = namedtuple("EpisodeLog", "touching open grain table count")
"""The grain–base episode log's arrays (``granflow.kernels.base_contacts``): per grain, whether it
touches the base and its open episode [start (s), grain velocity in (m/s), base velocity in
(m/s), work (J), largest overlap (m), then the grain's horizontal velocity vx, vy (m/s) and spin
ωx, ωy, ωz (rad/s, zero without rotation) in]; the ended episodes' grains and rows
(``EPISODE_FIELDS``) and their count (1,)."""

Scratch = namedtuple("Scratch", "velocity acceleration plus minus near torque pair_code pair_values contact_pairs "
                                 "contact_counts moved near_grains near_counts forced forced_grains forced_counts stash")
"""Per-call work space: a velocity and an acceleration (flat as ``Grains.position``; Verlet's
predicted velocity, Gear's velocity and acceleration), the per-grain pair-force sums ``plus``
and ``minus`` (flat 3N, zero between force evaluations), the near-wall-or-base mask (N,; the
single-thread kernel also sets it for the grains of touching pairs, whose accelerations it
computes), the torque sums (flat 3N, zero between force evaluations; empty without rotation),
and the threaded kernel's per-pair results: what each pair found (capacity,) uint8 and its forces,
torques and sums (capacity, 15) (the template's ``pair_contact``), and the pairs that touch or
were released, listed per block of the pair list from its first pair on (capacity,) int64, with
their count per block (blocks,) int64 (``pair_contacts``; all empty in the single-thread
kernel); the count of positions moved too far per block of them (blocks,) int64 (one block in
the single-thread kernel, a few per thread in the threaded one), and the near grains of each
block, listed in increasing order from the block's first grain on (N,) int64, with their
count per block (blocks,) int64 (``list_near``; the single-thread kernel's count is −1 before a
kernel call's first force evaluation: ``first_evaluation``); and in the threaded kernel, the
grains whose accelerations are not free fall: flags (N,) uint8, listed per block from its first
grain on as indices from it (N,) int64, and their count per block (blocks,) int64 (−1 before a
call's first evaluation; ``fall_where_forced``; all empty in the single-thread kernel); and rows
for the positions and velocities (m, m/s), then the rotations and angular velocities (rad,
rad/s), of the few grains per block whose accelerations are not free fall, (N // ``STASH_SHARE``,
6 or 12 with rotation) (``kick_drift_grains``; a block whose grains do not fit reads every
acceleration)."""

STASH_SHARE = 8
"""``Scratch.stash`` holds one grain in this many."""

OUT_WORST, OUT_KIND, OUT_A, OUT_B = 0, 1, 2, 3
"""Slots of ``Accumulators.out``."""
WORK, DISSIPATED, LID_WORK = 0, 1, 2
"""Columns of ``Accumulators.sums``."""
POWER, ELASTIC, BASE_FORCE, LID_FORCE = 0, 1, 2, 3
"""Columns of ``Accumulators.per_replica``."""
SUM_SPLIT, POWER_SPLIT = 3, 4
"""The first dissipation-split column of ``Accumulators.sums`` and of ``per_replica``."""
SPLIT_COLUMNS = 12
"""Pair types × mechanisms."""
PAIR_VALUES = 15
"""Columns of a pair's row in ``Scratch.pair_values``: the force on the first grain (3, N), the
torques on the first and the second grain (3 + 3, N m), then the template's ``pair_contact``
scalars (6)."""
