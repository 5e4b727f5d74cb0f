# Kernel fragment (see granflow/kernels/template/__init__.py): one force evaluation.


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def forces(t, base_z, base_u, grains, v, laws, constants, pairs, acceleration, scratch, totals, log):
    """Accelerations (m/s², flat 3N) at time t of the grains at ``grains.position`` moving at
    ``v`` (flat 3N, m/s), with the base at ``base_z`` (m) moving at ``base_u`` (m/s), into
    ``acceleration``; the grain–base episodes into the ``EpisodeLog`` ``log``, updated as
    ``BaseContactLog.record`` does; the largest overlap and the per-replica sums into the
    ``Accumulators`` ``totals`` (``out``, ``per_replica``).

    ``pairs`` is the current ``PairList`` (its ``counts[0]`` pairs); ``scratch.plus`` and
    ``scratch.minus`` must be zero on entry and are left zero. Each pair is ``pair_contact``: the
    single-thread kernel adds its result at once, the threaded one (``PARALLEL``) evaluates every
    pair on the threads into per-pair rows and then sums them per replica and per grain in pair
    order, so both give the same sums. The per-grain work runs in flat loops that vectorise; only
    grains that may touch a wall (the header's ``mark_near``), are still in a base episode or hold
    a wall history take the branchy path (``wall_contacts``, on one thread and in grain order: its
    sums and the episode log), visited as ``list_near`` listed them in ``scratch.near_grains``.
    The single-thread kernel gives free fall (``fall_again``) to the grains that do not have it
    yet, then lists, as one block, and computes the accelerations of the grains it marked, near a
    wall or in a touching pair (the others' sums stay zero, and free fall is exactly what zero sums
    give). The threaded kernel lists the grains of touching pairs as it sums the pairs per
    replica (``account_pairs``), computes their accelerations as it sums their pairs per grain
    (``gather_accelerations``; the others keep free fall), and takes ``scratch.near`` and its
    lists per block as its caller marked them (``step_grains`` or ``mark_near``)."""
    x, radius, replica = grains.position, grains.radius, grains.replica
    first, second, pair_count = pairs.first, pairs.second, pairs.counts[0]
    plus, minus, near, torque = scratch.plus, scratch.minus, scratch.near, scratch.torque
    out, per_replica = totals.out, totals.per_replica
    n = radius.shape[0]
    spin = 3 * n  # where the angular velocities start in v
    worst = 0.0
    out[OUT_KIND] = -1.0
    for r in range(per_replica.shape[0]):
        for c in range(per_replica.shape[1]):
            per_replica[r, c] = 0.0
    if PARALLEL:  # every pair at once into per-pair rows, then summed per grain and replica in pair order
        pair_contacts(grains, v, laws, constants, pairs, scratch, acceleration)
        worst = account_pairs(pairs, replica, per_replica, scratch, out)
        gather_accelerations(pairs, scratch, grains, constants.gravity, acceleration)
    else:
        mark_near_between(x, radius, log.touching, base_z, constants.walls, near)  # whole arrays: no ranges
        if SURFACE_FRICTION:  # a grain whose wall history must be released
            mark_wall_histories_between(grains, near, 0, n)
        table, tangential, rolling = laws.grain_grain, laws.grain_grain_sliders[0], laws.grain_grain_sliders[1]
        for p in range(pair_count):
            code, force, ti, tj, scalars = pair_contact(p, grains, v, constants, first, second, pairs.history,
                                                        pairs.held, table, tangential, rolling)
            if code == APART:
                continue
            i, j = first[p], second[p]
            worst = account_pair(per_replica, replica[i], code, scalars, worst, out, i, j)
            if code == TOUCHING:
                if GG_FRICTION:
                    for k in range(3):
                        torque[3 * i + k] += ti[k]
                        torque[3 * j + k] += tj[k]
                for k in range(3):
                    plus[3 * i + k] += force[k]
                    minus[3 * j + k] += force[k]
                near[i], near[j] = True, True  # forces to sum: the pass below takes it
    for r in range(per_replica.shape[0]):  # grain–grain normal damping: what the pairs dissipated but by friction
        per_replica[r, POWER_SPLIT] = per_replica[r, POWER] - per_replica[r, POWER_SPLIT + 1] \
            - per_replica[r, POWER_SPLIT + 2]
    if not PARALLEL:  # free fall where it is not yet, then the few grains with forces or near a wall, listed
        fall_again(acceleration, scratch, n, constants.gravity)
        scratch.near_counts[0] = list_near(near, scratch.near_grains, 0, scratch.near_counts[0])
    blocks = scratch.near_counts.shape[0]
    for block in range(blocks):  # the listed grains in increasing order
        listed = block * n // blocks
        for i in scratch.near_grains[listed:listed + scratch.near_counts[block]]:
            if not PARALLEL:  # plus becomes the pair force (N), minus is zeroed (gather_accelerations wrote plus)
                for k in range(3):
                    plus[3 * i + k] = 0.0 + (plus[3 * i + k] - minus[3 * i + k])
                    minus[3 * i + k] = 0.0
            worst = wall_contacts(i, t, base_z, base_u, grains, v, laws, constants, scratch, totals, log, worst)
            grain_accelerations(i, acceleration, plus, torque, grains, constants.gravity)
            if PARALLEL:  # in its block's list (fall_where_forced)
                list_forced(i, (scratch.forced, scratch.forced_grains, scratch.forced_counts))
    out[OUT_WORST] = worst


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def first_evaluation(scratch):
    """Mark the next force evaluation as the first of a kernel call: it then gives every grain
    free fall first (the acceleration array may be new), the single-thread kernel in
    ``fall_again``, the threaded one in ``fall_where_forced``."""
    scratch.near_counts[0] = -1
    for block in range(scratch.forced_counts.shape[0]):  # (none in the single-thread kernel)
        scratch.forced_counts[block] = -1


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def fall_again(acceleration, scratch, n, gravity):
    """The single-thread kernel's free fall (``free_fall``) of the n grains into ``acceleration``
    (m/s², rad/s²; flat as ``Grains.position``): of every grain at a call's first evaluation
    (``first_evaluation``), else of the grains listed at the previous one only. Every other grain
    has had free fall since, in this array: only the force evaluation writes it within a call, and
    it writes forces only into the grains it lists."""
    listed = scratch.near_counts[0]
    spin = 3 * n
    if listed < 0:
        free_fall(acceleration[:spin], acceleration[spin:], gravity)
        return
    for i in scratch.near_grains[:listed]:  # (the angular slice is empty without rotation)
        free_fall(acceleration[3 * i:3 * i + 3], acceleration[spin + 3 * i:spin + 3 * i + 3], gravity)


APART, TOUCHING, RELEASED = 0, 1, 2
"""What ``pair_contact`` found: apart (nothing to add), touching, or apart with a contact history
just released (its stored energy dissipated)."""


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def pair_contact(p, grains, v, constants, first, second, history, held, table, tangential, rolling):
    """Pair p (``first[p]``, ``second[p]``, its history row and ``held`` flag) of the
    ``PairList`` at the positions ``grains.position`` and velocities ``v``, with the grain–grain
    law and sub-model tables (``Laws``; arrays, not the records, so that numba's threads can
    take them):
    (APART, TOUCHING or RELEASED; the force on the first grain (N; the second gets its
    opposite); the torques on the first and second grain (N m); (damping power (W), elastic
    energy (J), tangential and rolling losses (W), their springs' energy (J), overlap / smaller
    radius)). Updates the pair's own history row and ``held`` flag only, so pairs may be
    evaluated in any order or at once."""
    x, radius, species = grains.position, grains.radius, grains.species
    i, j = first[p], second[p]
    zero = (0.0, 0.0, 0.0)
    d0, d1, d2 = pair_displacement(x, i, j, constants.period)  # nearest images: positions are unwrapped
    dist2 = d0 * d0 + d1 * d1 + d2 * d2
    reach = radius[i] + radius[j]
    if dist2 < reach * reach * TOUCH_MARGIN:  # else surely apart: no sqrt
        dist = math.sqrt(dist2)
        overlap = reach - dist
        if overlap > 0.0:
            n0, n1, n2 = d0 / dist, d1 / dist, d2 / dist
            rate = -((v[3 * i] - v[3 * j]) * n0 + (v[3 * i + 1] - v[3 * j + 1]) * n1
                     + (v[3 * i + 2] - v[3 * j + 2]) * n2)
            k = species[i] * constants.species + species[j]  # the species pair's row of the parameter tables
            pg = table[k]
            ri, rj = radius[i], radius[j]
            r_eff, m_eff = ri * rj / (ri + rj), 1.0 / (grains.inverse_mass[i] + grains.inverse_mass[j])
            f = GG_FORCE(overlap, rate, pg, r_eff, m_eff)
            power = damping_power(f, GG_FORCE(overlap, 0.0, pg, r_eff, m_eff), rate)
            elastic = GG_ENERGY(overlap, pg, r_eff, m_eff)
            f0, f1, f2 = f * n0, f * n1, f * n2
            ratio = overlap / min(ri, rj)
            if not GG_FRICTION:
                return TOUCHING, (f0, f1, f2), zero, zero, (power, elastic, 0.0, 0.0, 0.0, ratio)
            a, b, spin = 3 * i, 3 * j, 3 * radius.shape[0]
            motion = ((v[a] - v[b], v[a + 1] - v[b + 1], v[a + 2] - v[b + 2]),
                      (v[spin + a], v[spin + a + 1], v[spin + a + 2]), (v[spin + b], v[spin + b + 1], v[spin + b + 2]))
            sizes = (ri, rj, ri - 0.5 * overlap, rj - 0.5 * overlap, r_eff, m_eff, overlap)
            ft, ti, tj, losses, energy = GG_CONTACT((tangential[k], rolling[k]), history, p, (n0, n1, n2), motion,
                                                    sizes, f, constants.dt)
            held[p] = 1
            return (TOUCHING, (f0 + ft[0], f1 + ft[1], f2 + ft[2]), ti, tj,
                    (power, elastic, losses[0], losses[1], energy, ratio))
    if GG_FRICTION:
        was_held, losses = unhold(history, held, p, constants.dt)
        if was_held:
            return RELEASED, zero, zero, zero, (0.0, 0.0, losses[0], losses[1], 0.0, 0.0)
    return APART, zero, zero, zero, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def account_pair(per_replica, r, code, scalars, worst, out, i, j):
    """Add a touching or released pair's ``pair_contact`` scalars to replica r's sums (in the
    order the sums always took them) and, touching, its overlap to the running largest
    ``worst`` (``out`` then names pair i, j); returns the largest so far."""
    power, elastic, tangential, rolling, energy, ratio = scalars
    if code == TOUCHING:
        per_replica[r, POWER] += power
        per_replica[r, ELASTIC] += elastic
        if GG_FRICTION:
            account_friction(per_replica, r, 0, (tangential, rolling), energy)
        if ratio > worst:
            worst, out[OUT_KIND], out[OUT_A], out[OUT_B] = ratio, 0.0, i, j
    else:
        account_friction(per_replica, r, 0, (tangential, rolling), 0.0)
    return worst


@njit(cache=True, error_model="numpy", _nrt=False)
def wall_contact(contact, wall, i, t, grains, v, laws, constants, scratch, totals, log, worst):
    """Grain i against a wall of the cell at time t (s): ``contact`` is the wall primitive's
    (overlap, n0, n1, n2, rate) (overlap ≤ 0: apart); ``wall`` = (kind, slot, k, moves, speed,
    base_u): its pair type (1 grain_wall, 2 grain_base, 3 grain_lid), its index among the cell's
    walls of that type and among all, whether it moves with the base, its vertical speed (m/s)
    and the base's (m/s). Adds the force, the torque, the losses and the stored energy, logs the
    base's episodes and a moving lid's force; returns the largest overlap ratio so far
    (``worst``; ``out`` names its contact). Not inlined by numba: the walls of one pair type and
    motion call one compiled function (kind and ``moves`` are literals, which prune the other
    kinds' branches; the indices are not: ``cell_header``), where inlining it per wall multiplied
    the compile time by the walls; LLVM still inlines where it pays."""
    overlap, n0, n1, n2, rate = contact
    kind, slot, k, moves, speed, base_u = wall
    n, r, species, dt = grains.radius.shape[0], grains.replica[i], grains.species[i], constants.dt
    per_replica, row = totals.per_replica, slot * n + i
    if not overlap > 0.0:
        if kind == 2 and log.touching[i]:
            log_end(log, i, t, v, n, base_u)
        if kind == 1 and GW_FRICTION:
            release(grains.wall_history, grains.wall_held, row, per_replica, r, 1, dt)
        if kind == 2 and GB_FRICTION:
            release(grains.base_history, grains.base_held, row, per_replica, r, 2, dt)
        if kind == 3 and GL_FRICTION:
            release(grains.lid_history, grains.lid_held, row, per_replica, r, 3, dt)
        return worst
    r_eff, m_eff = grains.radius[i], 1.0 / grains.inverse_mass[i]  # against a wall: the grain's own
    if kind == 1:
        p = laws.grain_wall[species]
        f, elastic, energy = (GW_FORCE(overlap, rate, p, r_eff, m_eff), GW_FORCE(overlap, 0.0, p, r_eff, m_eff),
                              GW_ENERGY(overlap, p, r_eff, m_eff))
    elif kind == 2:
        p = laws.grain_base[species]
        f, elastic, energy = (GB_FORCE(overlap, rate, p, r_eff, m_eff), GB_FORCE(overlap, 0.0, p, r_eff, m_eff),
                              GB_ENERGY(overlap, p, r_eff, m_eff))
    else:
        p = laws.grain_lid[species]
        f, elastic, energy = (GL_FORCE(overlap, rate, p, r_eff, m_eff), GL_FORCE(overlap, 0.0, p, r_eff, m_eff),
                              GL_ENERGY(overlap, p, r_eff, m_eff))
    loss = damping_power(f, elastic, rate)
    per_replica[r, POWER] += loss
    per_replica[r, POWER_SPLIT + 3 * kind] += loss
    per_replica[r, ELASTIC] += energy
    if kind == 2:
        per_replica[r, BASE_FORCE] += f
    elif moves:  # a lid moving with the base works on the grains
        per_replica[r, LID_FORCE] += f * n2
    a, plus = 3 * i, scratch.plus
    plus[a] += f * n0
    plus[a + 1] += f * n1
    plus[a + 2] += f * n2
    if SURFACE_FRICTION:
        normal = (n0, n1, n2)
        motion, sizes = surface_motion(grains, v, i, (v[a], v[a + 1], v[a + 2] - speed), overlap)
        accounting = (per_replica, r, kind)
        if kind == 1 and GW_FRICTION:
            sliders = (laws.grain_wall_sliders[0][species], laws.grain_wall_sliders[1][species])
            surface_friction(GW_CONTACT(sliders, grains.wall_history, row, normal, motion, sizes, f, dt), i, scratch,
                             accounting)
            grains.wall_held[row] = 1
        if kind == 2 and GB_FRICTION:
            sliders = (laws.grain_base_sliders[0][species], laws.grain_base_sliders[1][species])
            surface_friction(GB_CONTACT(sliders, grains.base_history, row, normal, motion, sizes, f, dt), i, scratch,
                             accounting)
            grains.base_held[row] = 1
        if kind == 3 and GL_FRICTION:
            sliders = (laws.grain_lid_sliders[0][species], laws.grain_lid_sliders[1][species])
            surface_friction(GL_CONTACT(sliders, grains.lid_history, row, normal, motion, sizes, f, dt), i, scratch,
                             accounting)
            grains.lid_held[row] = 1
    ratio = overlap / grains.radius[i]
    if ratio > worst:
        worst, totals.out[OUT_KIND], totals.out[OUT_A], totals.out[OUT_B] = ratio, 1.0 + k, i, -1
    if kind == 2:
        log_touch(log, i, t, dt, overlap, v, n, base_u, f)
    return worst


@njit(**THREADED)
def mark_near(grains, touching, base_z, walls, scratch):
    """The threaded kernel's ``mark_range`` of every grain into ``scratch.near`` and
    ``scratch.near_grains``, in the ranges of ``scratch.moved``'s blocks, split over the threads."""
    n, near, blocks = grains.radius.shape[0], scratch.near, scratch.moved.shape[0]
    near_grains, near_counts = scratch.near_grains, scratch.near_counts
    for block in prange(blocks):
        near_counts[block] = mark_range(grains, touching, base_z, walls, near, near_grains, block * n // blocks,
                                        (block + 1) * n // blocks, near_counts[block])


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def mark_range(grains, touching, base_z, walls, near, listed, begin, end, previous):
    """``mark_near_between`` (the header's) and, with surface sub-models,
    ``mark_wall_histories_between`` of grains ``begin`` to ``end`` − 1 into ``near``; then
    ``list_near`` of them into ``listed`` from ``begin`` on (``previous``: its count at the last
    evaluation). Returns how many are near."""
    mark_near_between(grains.position[3 * begin:3 * end], grains.radius[begin:end], touching[begin:end], base_z,
                      walls, near[begin:end])
    if SURFACE_FRICTION:  # a grain whose wall history must be released
        mark_wall_histories_between(grains, near, begin, end)
    return list_near(near[begin:end], listed[begin:end], begin, previous)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def list_near(near, listed, first, previous):
    """The grains of a range whose ``near`` flag is set (views from its first grain, whose index
    is ``first``), into ``listed`` in increasing order; returns how many. The force evaluation
    then visits these few grains instead of testing every grain on one thread. No branch per
    grain: where ``previous`` (the range's count at the last evaluation; < 0: none) was below
    one in ``NEAR_RUN``, only the runs of that many grains with a flag set are listed (those of
    a wide bed's base layer at most), else every grain's slot is written."""
    count, size = 0, near.shape[0]
    sparse = 0 <= previous and previous * NEAR_RUN < size
    run = NEAR_RUN if sparse else max(size, 1)
    for begin in range(0, size, run):
        marks = near[begin:min(begin + run, size)]
        if sparse and not any_flag(marks):
            continue
        for i in range(marks.shape[0]):
            listed[count] = first + begin + i
            count += marks[i]
    return count


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def any_flag(marks):
    """Whether any of these flags is set, in a loop without an early exit (it vectorises)."""
    flagged = False
    for i in range(marks.shape[0]):
        flagged |= marks[i]
    return flagged


NEAR_RUN = 64
"""Grains per run of ``list_near``'s sparse pass."""


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def mark_wall_histories_between(grains, near, begin, end):
    """near[i] also where grain i (``begin`` ≤ i < ``end``) may hold a nonzero history row with
    some wall (its ``held`` flags, row s N + i of the s-th wall of a pair type: each wall's rows
    are read in order)."""
    n, marks = grains.radius.shape[0], near[begin:end]  # views: loops from 0 vectorise
    for flags in (grains.wall_held, grains.base_held, grains.lid_held):
        for s in range(flags.shape[0] // n):
            rows = flags[s * n + begin:s * n + end]
            for i in range(marks.shape[0]):
                marks[i] = marks[i] | (rows[i] != 0)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def log_touch(log, i, t, dt, overlap, v, n, base_velocity, force):
    """Grain i (of n, velocities ``v`` as ``forces`` takes them) overlaps the base at time t:
    open its episode if new (with its velocity and spin), add F u_b dt to its work."""
    touching, opened = log.touching, log.open
    if touching[i] == 0:
        touching[i] = 1
        opened[i, 0] = t
        opened[i, 1] = v[3 * i + 2]
        opened[i, 2] = base_velocity
        opened[i, 3] = 0.0
        opened[i, 4] = 0.0
        opened[i, 5] = v[3 * i]
        opened[i, 6] = v[3 * i + 1]
        rotating = v.shape[0] > 3 * n  # the angular velocities follow the velocities
        for k in range(3):
            opened[i, 7 + k] = v[3 * n + 3 * i + k] if rotating else 0.0
    opened[i, 3] += force * base_velocity * dt
    opened[i, 4] = max(opened[i, 4], overlap)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def log_end(log, i, t, v, n, base_velocity):
    """Grain i's episode ended at time t: append it (with the grain's velocity and spin in ``v``,
    as ``log_touch``) to the table of ended episodes."""
    opened, table, count = log.open, log.table, log.count
    k = count[0]
    log.grain[k] = i
    table[k, 0] = opened[i, 0]
    table[k, 1] = t
    table[k, 2] = opened[i, 1]
    table[k, 3] = opened[i, 2]
    table[k, 4] = v[3 * i + 2]
    table[k, 5] = base_velocity
    table[k, 6] = opened[i, 3]
    table[k, 7] = opened[i, 4]
    for c in range(5):  # horizontal velocity and spin at the first contact
        table[k, 8 + c] = opened[i, 5 + c]
    table[k, 13] = v[3 * i]
    table[k, 14] = v[3 * i + 1]
    rotating = v.shape[0] > 3 * n
    for c in range(3):
        table[k, 15 + c] = v[3 * n + 3 * i + c] if rotating else 0.0
    count[0] = k + 1
    log.touching[i] = 0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def accumulate(totals, base_u, dt):
    """Add this step's base work F u_b dt, dissipated energy P dt and moving lid's work (J) to
    ``totals.sums``."""
    sums, per_replica = totals.sums, totals.per_replica
    for r in range(per_replica.shape[0]):
        sums[r, WORK] += per_replica[r, BASE_FORCE] * base_u * dt
        sums[r, DISSIPATED] += per_replica[r, POWER] * dt
        sums[r, LID_WORK] += per_replica[r, LID_FORCE] * base_u * dt
        for k in range(0, SPLIT_COLUMNS, 3):  # per pair type: normal damping, then friction and rolling
            sums[r, SUM_SPLIT + k] += per_replica[r, POWER_SPLIT + k] * dt
            if ROTATION:  # (zero without sub-models)
                sums[r, SUM_SPLIT + k + 1] += per_replica[r, POWER_SPLIT + k + 1] * dt
                sums[r, SUM_SPLIT + k + 2] += per_replica[r, POWER_SPLIT + k + 2] * dt
