# Kernel fragment (see granflow/kernels/template/__init__.py): the entry points.


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def stop_early(totals, constants, log, n):
    """Whether a step loop must return: the overlap bound is exceeded (or NaN) or the episode
    log may not hold one more step's episodes (it must be drained)."""
    return not totals.out[OUT_WORST] <= constants.max_overlap or log.count[0] > log.table.shape[0] - n


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def kick(v, a, v_pred, e, finish, dt):
    """Element e of a velocity-Verlet pass: the previous step's closing half kick by ``finish``
    (s; 0 at the first step), the predicted velocity v + dt a into ``v_pred`` (the force
    evaluation's) and the opening half kick by dt/2 (s); returns the new velocity, which the
    drift by dt uses."""
    speed = v[e] + finish * a[e]
    v_pred[e] = speed + dt * a[e]
    speed += 0.5 * dt * a[e]
    v[e] = speed
    return speed


@njit(cache=True, error_model="numpy", _nrt=False)
def kick_drift(x, v, a, v_pred, finish, dt):
    """``kick`` and the drift x += dt v on every element (the rotations). Not inlined: LLVM
    vectorises this loop on its own, not split off the step loop's (0.7 µs of a 40-grain step)."""
    for e in range(x.shape[0]):
        x[e] = x[e] + dt * kick(v, a, v_pred, e, finish, dt)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def kick_drift_moved(x, v, a, v_pred, e, finish, dt, reference, axis_limit2):
    """``kick`` and the drift of position element e; returns whether it moved by more than
    √``axis_limit2`` since the last pair build (as ``moved_too_far``)."""
    position = x[e] + dt * kick(v, a, v_pred, e, finish, dt)
    x[e] = position
    d = position - reference[e]
    return d * d > axis_limit2


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def kick_drift_count(x, v, a, v_pred, finish, dt, reference, axis_limit2):
    """``kick_drift_moved`` of every position element of these arrays (views from a grain's
    first element: a loop from 0 vectorises, the count too); returns how many moved too far."""
    far = 0
    for e in range(reference.shape[0]):
        far += kick_drift_moved(x, v, a, v_pred, e, finish, dt, reference, axis_limit2)
    return far


@njit(cache=True, error_model="numpy", _nrt=False)
def kick_drift_grains(linear, angular, reference, axis_limit2, finish, dt, forced, fall, stash):
    """The velocity-Verlet pass over a range of grains: ``kick_drift_count`` of its positions and
    ``kick_drift`` of its rotations, ``linear`` and ``angular`` = (x, v, a, v_pred) views of them
    from its first element (the angular ones empty without rotation), ``reference`` its
    positions' views at the last pair build; returns how many position elements moved too far.

    ``forced`` = (list, count) names the range's grains whose accelerations may not be free fall
    (indices from its first grain; count < 0: any grain's). When they fit in ``stash`` (rows of
    their positions and velocities, then their rotations'), the pass does not read the
    accelerations: every grain gets free fall's (``fall``, ``fall_kick_drift``), then the listed
    grains are put back as they were and take theirs, their moved elements counted again. Most
    grains of a large bed that is not packed fly free between force evaluations, and the pass
    is bound by memory: one array less to read is a fifth to a third less time, and the same
    operations give the same numbers."""
    x, v, a, v_pred = linear
    spin_x, spin_v, spin_a, spin_pred = angular
    listed, count = forced
    if count < 0 or count > stash.shape[0]:
        far = kick_drift_count(x, v, a, v_pred, finish, dt, reference, axis_limit2)
        if ROTATION:
            kick_drift(spin_x, spin_v, spin_a, spin_pred, finish, dt)
        return far
    for row in range(count):
        g = listed[row]
        for k in range(3):
            stash[row, k], stash[row, 3 + k] = x[3 * g + k], v[3 * g + k]
            if ROTATION:
                stash[row, 6 + k], stash[row, 9 + k] = spin_x[3 * g + k], spin_v[3 * g + k]
    far = fall_kick_drift(x, v, v_pred, finish, dt, fall[0], reference, axis_limit2)
    if ROTATION:
        fall_kick_drift(spin_x, spin_v, spin_pred, finish, dt, fall[1], reference[:0], axis_limit2)
    for row in range(count):
        g = listed[row]
        for k in range(3):
            e = 3 * g + k
            d = x[e] - reference[e]  # as fall_kick_drift counted it
            far -= d * d > axis_limit2
            x[e], v[e] = stash[row, k], stash[row, 3 + k]
            far += kick_drift_moved(x, v, a, v_pred, e, finish, dt, reference, axis_limit2)
            if ROTATION:
                spin_x[e], spin_v[e] = stash[row, 6 + k], stash[row, 9 + k]
                spin_x[e] = spin_x[e] + dt * kick(spin_v, spin_a, spin_pred, e, finish, dt)
    return far


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def fall_kick_drift(x, v, v_pred, finish, dt, fall, reference, axis_limit2):
    """``kick_drift_count`` of these elements (views from a grain's first element) with the
    accelerations of free fall: ``fall`` is a whole number of grains' (m/s² or rad/s²), read
    instead of the acceleration array, in runs of its length (loops that vectorise); without a
    ``reference`` (rotations), ``kick_drift`` and no count."""
    width, size = fall.shape[0], x.shape[0]
    counted = reference.shape[0] > 0
    far = 0
    for begin in range(0, size, width):
        end = min(begin + width, size)
        xs, vs, predicted = x[begin:end], v[begin:end], v_pred[begin:end]
        if counted:
            far += kick_drift_count(xs, vs, fall, predicted, finish, dt, reference[begin:end], axis_limit2)
        else:
            for e in range(end - begin):
                xs[e] = xs[e] + dt * kick(vs, fall, predicted, e, finish, dt)
    return far


@njit(**THREADED)
def step_grains(grains, a, finish, dt, base_z, constants, pairs, scratch, touching):
    """The threaded kernel's pass over the grains (velocity Verlet, accelerations ``a``, the
    predicted velocities into ``scratch.velocity``), in ranges of grains split over the threads:
    each range's ``kick_drift_grains`` (the grains listed at the previous evaluation, in
    ``scratch.forced_grains``, take their accelerations, the others free fall's), and
    which of its grains may touch a wall (``mark_range``, with the base at ``base_z`` (m), into
    ``scratch.near`` and listed in ``scratch.near_grains``); each range's count of moved elements
    into ``scratch.moved``. Returns their total (an integer: the same for any split)."""
    x, v, v_pred, moved, near = grains.position, grains.velocity, scratch.velocity, scratch.moved, scratch.near
    near_grains, near_counts, stash = scratch.near_grains, scratch.near_counts, scratch.stash
    listed, counts, fall = scratch.forced_grains, scratch.forced_counts, constants.fall
    reference, axis_limit2, radius = pairs.reference, constants.axis_limit2, grains.radius
    n, blocks, rows = radius.shape[0], moved.shape[0], stash.shape[0]
    for block in prange(blocks):
        begin, end = block * n // blocks, (block + 1) * n // blocks
        b, e = 3 * begin, 3 * end  # views of the range (loops from 0)
        sb, se = (3 * (n + begin), 3 * (n + end)) if ROTATION else (0, 0)  # the range's rotations (or none)
        moved[block] = kick_drift_grains((x[b:e], v[b:e], a[b:e], v_pred[b:e]), (x[sb:se], v[sb:se], a[sb:se],
                                         v_pred[sb:se]), reference[b:e], axis_limit2, finish, dt,
                                         (listed[begin:end], counts[block]), fall,
                                         stash[begin * rows // n:end * rows // n])
        near_counts[block] = mark_range(grains, touching, base_z, constants.walls, near, near_grains, begin, end,
                                        near_counts[block])
    far = 0
    for block in range(blocks):
        far += moved[block]
    return far


@njit(cache=True, error_model="numpy", _nrt=False)
def run_verlet(steps, motion, grains, acceleration, laws, constants, pairs, totals, log, scratch):
    """Advance ``steps`` velocity-Verlet steps (see ``granflow.integrate.verlet``) from the
    acceleration at the start, ``acceleration`` (flat 3N, m/s², left at the end's), with the
    base at ``motion`` (a ``BaseMotion`` of these steps); ``totals.sums`` accumulates each
    replica's base work and dissipation. Returns the steps done: fewer when the pair arrays
    overflow (``pairs.counts[0]`` < 0; cannot happen below the overlap bound) or ``stop_early``.

    Each step's closing half kick is applied in the same pass as the next step's opening kick
    and drift (``kick``: the same operations, in the same order, per element), and the
    displacement since the last pair build is measured in that pass too.

    ``steps`` = ``EVALUATION`` (−1) takes no step: one force evaluation at ``grains``' positions
    and velocities (copied into ``scratch.velocity``, which the force evaluation reads), at
    ``motion``'s first time and base, into ``acceleration`` (both integrators' start),
    refreshing the pair list as a step would; ``log`` is written to (give a scratch copy to keep
    it unchanged). It returns 1, or 0 when the pair arrays are too small. The evaluation
    is this loop's, not a function of its own, so that the force evaluation, which numba inlines
    where it is called, is compiled once per kernel (a third of its compile time).
    """
    x, v, a, v_pred, reference = grains.position, grains.velocity, acceleration, scratch.velocity, pairs.reference
    dt, axis_limit2 = constants.dt, constants.axis_limit2
    replicas = totals.per_replica.shape[0]
    m, positions = x.shape[0], reference.shape[0]  # m > positions: the rotations follow the positions
    n = grains.radius.shape[0]
    half = 0.5 * dt
    evaluation = steps == EVALUATION
    done = 1 if evaluation else steps
    first_evaluation(scratch)
    for s in range(done):
        finish = half if s > 0 else 0.0  # the previous step's closing kick (v + 0.0 a = v)
        if evaluation:  # no kick: the force evaluation takes the velocities as they are
            far = 1 if moved_too_far(x, reference, axis_limit2) else 0
            for e in range(m):
                v_pred[e] = v[e]
            if PARALLEL:  # the threaded force evaluation takes them marked
                mark_near(grains, log.touching, motion.position[s], constants.walls, scratch)
        elif PARALLEL:  # one pass over the grains, which marks those near a wall too
            far = step_grains(grains, a, finish, dt, motion.position[s], constants, pairs, scratch, log.touching)
        else:  # flat loops that LLVM vectorises, the count too; the grains listed at the last evaluation
            far = kick_drift_grains((x[:positions], v[:positions], a[:positions], v_pred[:positions]),
                                    (x[positions:], v[positions:], a[positions:], v_pred[positions:]), reference,
                                    axis_limit2, finish, dt, (scratch.near_grains, scratch.near_counts[0]),
                                    constants.fall, scratch.stash)
        if not refresh_pairs(x, far > 0, grains, replicas, constants, pairs):
            done = s
            break
        forces(motion.times[s], motion.position[s], motion.velocity[s], grains, v_pred, laws, constants, pairs, a,
               scratch, totals, log)
        if evaluation:
            return done
        accumulate(totals, motion.velocity[s], dt)
        if stop_early(totals, constants, log, n):
            done = s + 1
            break
    if done > 0:
        for e in range(m):
            v[e] += half * a[e]
    return done


@njit(cache=True, error_model="numpy", _nrt=False)
def run_gear(steps, motion, grains, gear, laws, constants, pairs, totals, log, scratch):
    """Advance ``steps`` Gear predictor–corrector steps on ``gear`` (a
    ``granflow.integrate.gear.GearState``: scaled derivatives, corrector coefficients, Pascal
    matrix, flush threshold); otherwise as ``run_verlet``, whose ``EVALUATION`` gives its start."""
    scaled, alpha, pascal, flush_below = gear
    x, v, velocity, a = grains.position, grains.velocity, scratch.velocity, scratch.acceleration
    dt = constants.dt
    replicas = totals.per_replica.shape[0]
    values, m = scaled.shape[0], scaled.shape[1]
    n = grains.radius.shape[0]
    first_evaluation(scratch)
    for s in range(steps):
        for j in range(values - 1):
            for k in range(j + 1, values):
                c = pascal[k, j]
                for e in range(m):
                    scaled[j, e] += c * scaled[k, e]
        for e in range(m):
            x[e] = scaled[0, e]
            velocity[e] = scaled[1, e] / dt
        if not refresh_pairs(x, moved_too_far(x, pairs.reference, constants.axis_limit2), grains, replicas,
                             constants, pairs):
            return s
        if PARALLEL:  # the threaded force evaluation takes them marked
            mark_near(grains, log.touching, motion.position[s], constants.walls, scratch)
        forces(motion.times[s], motion.position[s], motion.velocity[s], grains, velocity, laws, constants, pairs, a,
               scratch, totals, log)
        for e in range(m):
            delta = 0.5 * dt * dt * a[e] - scaled[2, e]
            for k in range(values):
                value = scaled[k, e] + alpha[k] * delta
                scaled[k, e] = 0.0 if abs(value) < flush_below else value  # as Gear's FLUSH_BELOW
        for e in range(m):
            x[e] = scaled[0, e]
            v[e] = scaled[1, e] / dt
        accumulate(totals, motion.velocity[s], dt)
        if stop_early(totals, constants, log, n):
            return s + 1
    return steps
