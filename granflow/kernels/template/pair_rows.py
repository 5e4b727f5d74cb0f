# Kernel fragment (see granflow/kernels/template/__init__.py): the threaded kernel's per-pair rows.


@njit(**THREADED)
def pair_contacts(grains, v, laws, constants, pairs, scratch, acceleration):
    """``pair_contact`` of every pair of the list at once, in ``scratch.contact_counts``' number
    of blocks of the list (a few per thread), into ``scratch.pair_code`` and the
    ``PAIR_VALUES`` columns of ``scratch.pair_values`` (rows of apart pairs are left as they
    were); each block lists its pairs that touch or were released, in increasing order, from
    its first pair on in ``scratch.contact_pairs``, and their count in
    ``scratch.contact_counts``. Each block also gives free fall back to its range of grains
    listed at the previous evaluation (``fall_where_forced``, into ``acceleration``), before
    ``account_pairs`` lists this one's. The loop takes arrays and flat records only (numba's
    threads cannot take nested ones)."""
    first, second, history, held = pairs.first, pairs.second, pairs.history, pairs.held
    table, tangential, rolling = laws.grain_grain, laws.grain_grain_sliders[0], laws.grain_grain_sliders[1]
    codes, values, contacts, contact_counts = scratch.pair_code, scratch.pair_values, scratch.contact_pairs, \
        scratch.contact_counts
    flags, listed, forced_counts = scratch.forced, scratch.forced_grains, scratch.forced_counts
    pair_count, n, blocks = pairs.counts[0], grains.radius.shape[0], contact_counts.shape[0]
    spin, gravity = 3 * n, constants.gravity
    for block in prange(blocks):
        b, e = block * n // blocks, (block + 1) * n // blocks
        fall_where_forced(acceleration[3 * b:3 * e], acceleration[spin + 3 * b:spin + 3 * e] if ROTATION
                          else acceleration[:0], (flags[b:e], listed[b:e], forced_counts[block:block + 1]), gravity)
        begin = block * pair_count // blocks
        pair_block((begin, (block + 1) * pair_count // blocks), grains, v, constants, (first, second, history, held),
                   (table, tangential, rolling), (codes, values, contacts[begin:], contact_counts[block:block + 1]))


@njit(cache=True, error_model="numpy", _nrt=False)
def pair_block(between, grains, v, constants, pairs, laws, rows):
    """``pair_contacts`` of pairs ``between[0]`` to ``between[1]`` − 1 of the list (``pairs`` =
    (first, second, history, held), ``laws`` = (table, tangential, rolling)) into ``rows`` = (codes,
    values, the list of those that touch or were released from the first one on, and its count
    (1,)). A function of its own: numba's threads cannot take the tuples in their loop (and drop
    the count when it is returned into an array element in it)."""
    first, second, history, held = pairs
    table, tangential, rolling = laws
    codes, values, listed, count = rows
    found = 0
    for p in range(between[0], between[1]):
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
            listed[found] = p
            found += 1
    count[0] = found


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def account_pairs(pairs, replica, per_replica, scratch, out):
    """``account_pair`` of every pair that touches or was released (``pair_contacts``' lists), in
    the list's order (one thread: the replicas' sums and the largest overlap come out as from the
    loop over pairs); lists the grains of each touching pair (``list_forced``), whose
    accelerations ``gather_accelerations`` then computes. Returns the largest overlap."""
    codes, values, contacts, contact_counts = scratch.pair_code, scratch.pair_values, scratch.contact_pairs, \
        scratch.contact_counts
    forced = (scratch.forced, scratch.forced_grains, scratch.forced_counts)
    count, blocks = pairs.counts[0], contact_counts.shape[0]
    worst = 0.0
    for block in range(blocks):
        begin = block * count // blocks
        for p in contacts[begin:begin + contact_counts[block]]:
            code, i, j = codes[p], pairs.first[p], pairs.second[p]
            scalars = (values[p, 9], values[p, 10], values[p, 11], values[p, 12], values[p, 13], values[p, 14])
            worst = account_pair(per_replica, replica[i], code, scalars, worst, out, i, j)
            if code == TOUCHING:
                list_forced(i, forced)
                list_forced(j, forced)
    return worst


@njit(**THREADED)
def gather_accelerations(pairs, scratch, grains, gravity, acceleration):
    """Each listed grain's pair force (N) and pair torque (N m) from the per-pair rows (threads
    over ranges of grains), each sum in the pair list's order: the forces as the first grain,
    less those as the second; the torques as the second grain (its partners of lower index,
    listed earlier), then as the first. So every sum takes its terms in the order the loop over
    pairs adds them, for any number of threads (``PairIndex``). The grains are those of touching
    pairs, as ``account_pairs`` listed them per block; the others' accelerations stay free fall.
    A grain that may touch a wall (``scratch.near``) gets them in ``scratch.plus`` and
    ``scratch.torque`` for its wall contacts; the others get their accelerations (m/s², rad/s²,
    flat as ``Grains.position``) into ``acceleration`` at once, as ``grain_accelerations``
    computes them (``gather_grain``)."""
    codes, values, near, plus, torque = scratch.pair_code, scratch.pair_values, scratch.near, scratch.plus, scratch.torque
    listed, counts = scratch.forced_grains, scratch.forced_counts
    first_start, second_start, by_second = pairs.index  # arrays: numba's threads cannot take the records
    inverse_mass, inverse_inertia = grains.inverse_mass, grains.inverse_inertia
    n, blocks = inverse_mass.shape[0], counts.shape[0]
    spin = 3 * n
    for block in prange(blocks):
        b = block * n // blocks
        gather_block(listed[b:b + counts[block]], b, (codes, values, by_second), (first_start, second_start), near,
                     (plus, torque), (inverse_mass, inverse_inertia), gravity, (acceleration[:spin], acceleration[spin:]))


@njit(cache=True, error_model="numpy", _nrt=False)
def gather_block(listed, first, rows, starts, near, sums, inverses, gravity, accelerations):
    """``gather_grain`` of the grains ``listed`` (indices from grain ``first``) of a block, with
    ``gather_accelerations``' arrays. A function of its own: numba's threads cannot take sums
    kept as tuples in their loop, and one call per block costs nothing."""
    for g in listed:
        gather_grain(first + g, rows, starts, near, sums, inverses, gravity, accelerations)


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
    """Grain g has accelerations that are not free fall: listed once in its block's list of
    ``forced`` (flags (N,), lists (N,) and their counts (blocks,); ``fall_where_forced``), as its
    index from the block's first grain."""
    flags, listed, counts = forced
    if not flags[g]:
        flags[g] = 1
        n, blocks = flags.shape[0], counts.shape[0]
        block = g * blocks // n  # the block (grains k n // blocks to (k + 1) n // blocks − 1) holding g:
        while g >= (block + 1) * n // blocks:  # this one or a later one, past empty blocks
            block += 1
        begin = block * n // blocks
        listed[begin + counts[block]] = g - begin
        counts[block] += 1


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
    """Grain g's pair sums (``rows`` = (codes, values, by_second), ``starts`` = (first_start,
    second_start)): into ``sums`` if it is ``near`` a wall, else as its accelerations."""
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
    else:
        for k in range(3):
            linear[3 * g + k] = (0.0 + (own[k] - opposite[k])) * inverse_mass[g]
            if ROTATION:
                angular[3 * g + k] = spin[k] * inverse_inertia[g]
        linear[3 * g + 2] -= gravity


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
