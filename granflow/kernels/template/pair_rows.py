# Kernel fragment (see granflow/kernels/template/__init__.py): the threaded kernel's per-pair rows.


@njit(**THREADED)
def pair_contacts(grains, v, laws, constants, pairs, codes, values):
    """``pair_contact`` of every pair of the list at once (threads), into ``codes`` and the
    ``PAIR_VALUES`` columns of ``values`` (rows of apart pairs are left as they were). The loop
    takes arrays and flat records only (numba's threads cannot take nested ones)."""
    first, second, history, held = pairs.first, pairs.second, pairs.history, pairs.held
    table, tangential, rolling = laws.grain_grain, laws.grain_grain_sliders[0], laws.grain_grain_sliders[1]
    for p in prange(pairs.counts[0]):
        code, force, ti, tj, scalars = pair_contact(p, grains, v, constants, first, second, history, held, table,
                                                    tangential, rolling)
        codes[p] = code
        if code != APART:
            for k in range(3):
                values[p, k] = force[k]
                values[p, 3 + k] = ti[k]
                values[p, 6 + k] = tj[k]
            for k in range(6):
                values[p, 9 + k] = scalars[k]


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def account_pairs(pairs, replica, per_replica, codes, values, out):
    """``account_pair`` of every pair in the list's order (one thread: the replicas' sums and
    the largest overlap come out as from the loop over pairs); returns the largest overlap."""
    worst = 0.0
    for p in range(pairs.counts[0]):
        code = codes[p]
        if code != APART:
            i, j = pairs.first[p], pairs.second[p]
            scalars = (values[p, 9], values[p, 10], values[p, 11], values[p, 12], values[p, 13], values[p, 14])
            worst = account_pair(per_replica, replica[i], code, scalars, worst, out, i, j)
    return worst


@njit(**THREADED)
def gather_accelerations(pairs, scratch, grains, gravity, acceleration):
    """Each grain's pair force (N) and pair torque (N m) from the per-pair rows (threads over
    ranges of grains), each sum in the pair list's order: the forces as the first grain, less
    those as the second; the torques as the second grain (its partners of lower index, listed
    earlier), then as the first. So every sum takes its terms in the order the loop over pairs
    adds them, for any number of threads (``PairIndex``). A grain that may touch a wall
    (``scratch.near``) gets them in ``scratch.plus`` and ``scratch.torque`` for its wall
    contacts; the others get their accelerations (m/s², rad/s², flat as ``Grains.position``)
    into ``acceleration`` at once, as ``grain_accelerations`` computes them (``gather_block``)."""
    codes, values, near, plus, torque = scratch.pair_code, scratch.pair_values, scratch.near, scratch.plus, scratch.torque
    flags, listed, counts = scratch.forced, scratch.forced_grains, scratch.forced_counts
    first, second = pairs.first, pairs.second  # arrays: numba's threads cannot take the records
    first_start, second_start, by_second = pairs.index
    inverse_mass, inverse_inertia = grains.inverse_mass, grains.inverse_inertia
    n = inverse_mass.shape[0]
    blocks = scratch.moved.shape[0]  # the drift's blocks: a few per thread
    for block in prange(blocks):
        b, e = block * n // blocks, (block + 1) * n // blocks  # views of the range: its loop starts at 0
        spin = acceleration[3 * (n + b):3 * (n + e)] if ROTATION else acceleration[:0]
        gather_block((codes, values, first, second, by_second), (b, first_start[b:e + 1], second_start[b:e + 1]),
                     near[b:e], (plus[3 * b:3 * e], torque[3 * b:3 * e] if ROTATION else torque),
                     (inverse_mass[b:e], inverse_inertia[b:e] if ROTATION else inverse_inertia), gravity,
                     (acceleration[3 * b:3 * e], spin), (flags[b:e], listed[b:e], counts[block:block + 1]))


@njit(cache=True, error_model="numpy", _nrt=False)
def gather_block(rows, starts, near, sums, inverses, gravity, accelerations, forced):
    """``gather_accelerations`` of a range of grains: ``rows`` = (codes, values, first, second,
    by_second) of every pair; ``starts`` = (the range's first grain, and its first_start and
    second_start: one more than its grains); the range's ``near``, ``sums`` (plus, torque),
    ``inverses`` (1/m, 1/I), ``accelerations`` (linear, angular) and ``forced`` (its grains whose
    accelerations are not free fall: flags, their list and its count), views from its first grain.

    Every grain first has the accelerations of no pair force (``fall_where_forced``); then
    ``gather_grain`` sums the pairs of each grain in a touching pair, found from the range's
    pairs (as the first grain, then as the second), once per touching pair (it writes the same
    sums each time). Testing every grain instead, a branch taken by a few grains in no pattern,
    cost most of this pass (at 10⁵ grains, 0.17 listed pairs per grain). A function of its own:
    numba's threads cannot take sums kept as tuples in their loop, and one call per block costs
    nothing."""
    codes, values, first, second, by_second = rows
    begin, first_start, second_start = starts
    linear, angular = accelerations
    fall_where_forced(linear, angular, forced, gravity)
    pair_rows, index, grains = (codes, values, by_second), (first_start, second_start), near.shape[0]
    for p in range(first_start[0], first_start[grains]):
        if codes[p] == TOUCHING:
            g = first[p] - begin
            if gather_grain(g, pair_rows, index, near, sums, inverses, gravity, accelerations):
                list_forced(g, forced)
    for q in range(second_start[0], second_start[grains]):
        p = by_second[q]
        if codes[p] == TOUCHING:
            g = second[p] - begin
            if gather_grain(g, pair_rows, index, near, sums, inverses, gravity, accelerations):
                list_forced(g, forced)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def fall_where_forced(linear, angular, forced, gravity):
    """The threaded kernel's free fall (``free_fall``) of a range of grains (views from its first
    grain): of all of them at a kernel call's first evaluation (their count is −1:
    ``first_evaluation``), else of those listed in ``forced`` (flags, list, count) at the previous
    one, whose flags are cleared and list emptied. Every other grain has had free fall since, in
    this array: within a call only the force evaluation writes it, and it lists the grains whose
    accelerations it writes (``list_forced``)."""
    flags, listed, count = forced
    if count[0] < 0:
        free_fall(linear, angular, gravity)
        for g in range(flags.shape[0]):
            flags[g] = 0
    else:
        for g in listed[:count[0]]:  # (the angular slice is empty without rotation)
            free_fall(linear[3 * g:3 * g + 3], angular[3 * g:3 * g + 3], gravity)
            flags[g] = 0
    count[0] = 0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def list_forced(g, forced):
    """Grain g of a range (its index from the range's first grain) has accelerations that are not
    free fall: listed in ``forced`` (flags, list, count; ``fall_where_forced``) once."""
    flags, listed, count = forced
    if not flags[g]:
        flags[g] = 1
        listed[count[0]] = g
        count[0] += 1


@njit(cache=True, error_model="numpy", _nrt=False)
def free_fall(linear, angular, gravity):
    """The accelerations of grains without forces (m/s², rad/s²; views from a grain's first
    element, so that the loops start at 0 and vectorise), as ``gather_grain`` and
    ``grain_accelerations`` compute them from empty sums: (0.0 + (0.0 − 0.0)) / m = +0.0 and
    0.0 / I = +0.0 for any finite 1/m and 1/I, but gravity (m/s², down). Both kernels give it
    to every grain at a kernel call's first force evaluation, later to the grains that had forces
    at the previous one (``fall_again``, ``fall_where_forced``)."""
    for g in range(linear.shape[0] // 3):
        linear[3 * g] = 0.0
        linear[3 * g + 1] = 0.0
        linear[3 * g + 2] = 0.0 - gravity
    for e in range(angular.shape[0]):
        angular[e] = 0.0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def gather_grain(g, rows, starts, near, sums, inverses, gravity, accelerations):
    """Grain g's pair sums, in ``gather_block``'s views (``rows`` = (codes, values, by_second),
    ``starts`` = (first_start, second_start)): into ``sums`` if it is ``near`` a wall, else as
    its accelerations; returns whether it wrote them."""
    codes, values, by_second = rows
    first_start, second_start = starts
    plus, torque = sums
    inverse_mass, inverse_inertia = inverses
    linear, angular = accelerations
    own, opposite, spin = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for q in range(second_start[g], second_start[g + 1]):
        p = by_second[q]
        if codes[p] == TOUCHING:
            opposite = add_row(opposite, values, p, 0)
            if GG_FRICTION:
                spin = add_row(spin, values, p, 6)
    for p in range(first_start[g], first_start[g + 1]):
        if codes[p] == TOUCHING:
            own = add_row(own, values, p, 0)
            if GG_FRICTION:
                spin = add_row(spin, values, p, 3)
    if near[g]:
        for k in range(3):
            plus[3 * g + k] = 0.0 + (own[k] - opposite[k])
            if ROTATION:
                torque[3 * g + k] = spin[k]
        return False
    for k in range(3):
        linear[3 * g + k] = (0.0 + (own[k] - opposite[k])) * inverse_mass[g]
        if ROTATION:
            angular[3 * g + k] = spin[k] * inverse_inertia[g]
    linear[3 * g + 2] -= gravity
    return True


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def grain_accelerations(i, acceleration, plus, torque, grains, gravity):
    """Grain i's accelerations (m/s², rad/s²) from its force and torque sums (N, N m), which are
    zeroed: F/m with gravity (m/s², down) and τ/I."""
    spin_at = 3 * grains.radius.shape[0]
    for k in range(3):
        acceleration[3 * i + k] = plus[3 * i + k] * grains.inverse_mass[i]
        plus[3 * i + k] = 0.0
        if ROTATION:
            acceleration[spin_at + 3 * i + k] = torque[3 * i + k] * grains.inverse_inertia[i]
            torque[3 * i + k] = 0.0
    acceleration[3 * i + 2] -= gravity


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def add_row(sums, values, p, column):
    """``sums`` (3 components) plus pair p's columns ``column`` .. ``column`` + 2 of ``values``."""
    return sums[0] + values[p, column], sums[1] + values[p, column + 1], sums[2] + values[p, column + 2]
