"""Source text of the compiled step kernel (numba); not imported as a module.

``granflow.kernels.numba_backend`` writes this text, after a header that binds the three pair
types' contact-law functions, into one generated module per combination of laws, and imports
it. Numba caches each generated module's compiled code on disk (``cache=True``), so a second
run with the same laws pays no compilation. The header defines ``TOUCH_MARGIN`` (from
``granflow.kernels.numpy_forces``) and, for each pair type PT in GG (grain–grain), GW
(grain–wall), GB (grain–base)::

    PT_FORCE(overlap, rate, parameters) -> force (N)        # the law's normal_force, clipped
    PT_ENERGY(overlap, parameters) -> energy (J)            # the law's elastic_energy

Every arithmetic step below mirrors ``granflow.kernels.numpy_forces`` in the same order, so the
two backends agree to rounding; per-grain pair forces are summed in the same (sorted) pair order
into separate "first" and "second" sums, as ``np.bincount`` does.

Layout and speed. Per-grain vectors are flat arrays of 3N values (grain-major: x0 y0 z0 x1 ...,
the memory of an (N, 3) C array), so the per-grain loops run over contiguous memory and
vectorise. The kernels allocate nothing and are compiled without numba's reference counting
(``_nrt=False``): every buffer comes from ``NumbaStepper``. With reference counting, each
array handed to an inlined function costs an atomic increment and decrement per step, which on
the 40-grain bed was half the step time.

Replicas. Grain i belongs to replica ``replica[i]`` (grains of a replica are contiguous); pairs
are only formed within a replica and the energy accumulators are kept per replica, so R
replicas in one state evolve exactly as R separate runs.
"""
import math

from numba import njit

OUT_WORST, OUT_KIND, OUT_A, OUT_B = 0, 1, 2, 3
"""Slots of ``out``: largest overlap / radius, its contact's kind (0 pair, 1 wall, 2 base, −1
none) and the grains a, b (−1: none) of that contact."""
POWER, ELASTIC, BASE_FORCE = 0, 1, 2
"""Columns of ``per_replica`` (R, 3): dissipation power (W), elastic energy (J) and total base
force (N) at the last force evaluation."""


@njit(cache=True, error_model="numpy", _nrt=False)
def build_pairs(x, replica, replicas, cutoff, first, second, cells):
    """Sorted (i < j) pairs of one replica closer than ``cutoff`` (m), by a cell list; returns
    the number of pairs, or −(number needed) when ``first``/``second`` are too small.

    ``cells`` = (head, following, cell_of, partners, bounds, dims) are scratch buffers
    (``bounds``: lowest coordinate and extent per axis, m); ``head`` bounds the number of
    cells, which are widened beyond ``cutoff`` when the grains spread over more (a cell list
    stays exact with cells at least ``cutoff`` wide)."""
    head, following, cell_of, partners, bounds, dims = cells
    n = replica.shape[0]
    lo, extent = bounds[:3], bounds[3:]
    width = cutoff
    for k in range(3):
        lo[k] = x[k]
        hi = x[k]
        for i in range(1, n):
            lo[k] = min(lo[k], x[3 * i + k])
            hi = max(hi, x[3 * i + k])
        extent[k] = hi - lo[k]
    while True:
        total = replicas
        for k in range(3):
            dims[k] = max(1, int(extent[k] / width) + 1)
            total *= dims[k]
        if total <= head.shape[0]:
            break
        width *= 1.26  # about 2^(1/3): halves the cell count
    for c in range(total):
        head[c] = -1
    for i in range(n - 1, -1, -1):  # each cell's list then runs in increasing grain order
        for k in range(3):
            cell_of[3 * i + k] = min(dims[k] - 1, int((x[3 * i + k] - lo[k]) / width))
        c = ((replica[i] * dims[0] + cell_of[3 * i]) * dims[1] + cell_of[3 * i + 1]) * dims[2] + cell_of[3 * i + 2]
        following[i] = head[c]
        head[c] = i
    cutoff2 = cutoff * cutoff
    count = 0
    for i in range(n):
        found = 0
        for dx in range(-1, 2):
            cx = cell_of[3 * i] + dx
            if cx < 0 or cx >= dims[0]:
                continue
            for dy in range(-1, 2):
                cy = cell_of[3 * i + 1] + dy
                if cy < 0 or cy >= dims[1]:
                    continue
                for dz in range(-1, 2):
                    cz = cell_of[3 * i + 2] + dz
                    if cz < 0 or cz >= dims[2]:
                        continue
                    j = head[((replica[i] * dims[0] + cx) * dims[1] + cy) * dims[2] + cz]
                    while j >= 0:
                        if j > i:
                            d2 = 0.0
                            for k in range(3):
                                d = x[3 * i + k] - x[3 * j + k]
                                d2 += d * d
                            if d2 < cutoff2:
                                m = found  # insertion sort: a grain has few partners
                                while m > 0 and partners[m - 1] > j:
                                    partners[m] = partners[m - 1]
                                    m -= 1
                                partners[m] = j
                                found += 1
                        j = following[j]
        for m in range(found):
            if count < first.shape[0]:
                first[count] = i
                second[count] = partners[m]
            count += 1
    return count if count <= first.shape[0] else -count


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def forces(t, dt, x, v, z_b, u_b, radius, replica, inverse_mass, gravity, wall_reach2, cell_radius, base, pg, pw, pb,
           first, second, pair_count, acceleration, plus, minus, near, out, per_replica, log):
    """Accelerations (m/s², flat 3N) at time t into ``acceleration``; grain–base episodes into
    ``log`` = (touching, open, grain, table, count), the arrays of
    ``granflow.kernels.base_contacts.BaseContactLog``, updated as its ``record`` does; ``out``
    and ``per_replica`` as described by OUT_* and the per-replica columns above.

    ``inverse_mass``: 1/m per grain (1/kg); ``gravity`` (m/s², down); ``wall_reach2``: the
    squared distance from the axis (m²) beyond which a grain may touch the side wall (−1 when
    it always may, +inf without a wall). ``plus``, ``minus`` (3N), ``near`` (N): scratch;
    ``plus`` and ``minus`` must be zero on entry and are left zero. The per-grain work runs in
    flat loops that vectorise; only grains near the wall or the base, or still in a base
    episode, take the branchy path."""
    n = radius.shape[0]
    worst = 0.0
    out[OUT_KIND] = -1.0
    for r in range(per_replica.shape[0]):
        per_replica[r, POWER] = 0.0
        per_replica[r, ELASTIC] = 0.0
        per_replica[r, BASE_FORCE] = 0.0
    for p in range(pair_count):
        i = first[p]
        j = second[p]
        d0 = x[3 * i] - x[3 * j]
        d1 = x[3 * i + 1] - x[3 * j + 1]
        d2 = x[3 * i + 2] - x[3 * j + 2]
        dist2 = d0 * d0 + d1 * d1 + d2 * d2
        reach = radius[i] + radius[j]
        if dist2 >= reach * reach * TOUCH_MARGIN:  # surely apart: skip the sqrt
            continue
        dist = math.sqrt(dist2)
        overlap = reach - dist
        if overlap > 0.0:
            n0, n1, n2 = d0 / dist, d1 / dist, d2 / dist
            rate = -((v[3 * i] - v[3 * j]) * n0 + (v[3 * i + 1] - v[3 * j + 1]) * n1
                     + (v[3 * i + 2] - v[3 * j + 2]) * n2)
            f = GG_FORCE(overlap, rate, pg)
            r = replica[i]
            per_replica[r, POWER] += (f - GG_FORCE(overlap, 0.0, pg)) * rate
            per_replica[r, ELASTIC] += GG_ENERGY(overlap, pg)
            plus[3 * i] += f * n0
            plus[3 * i + 1] += f * n1
            plus[3 * i + 2] += f * n2
            minus[3 * j] += f * n0
            minus[3 * j + 1] += f * n1
            minus[3 * j + 2] += f * n2
            ratio = overlap / min(radius[i], radius[j])
            if ratio > worst:
                worst, out[OUT_KIND], out[OUT_A], out[OUT_B] = ratio, 0.0, i, j
    for e in range(3 * n):  # plus becomes the total force (N)
        plus[e] = 0.0 + (plus[e] - minus[e])
    touching = log[0]
    for i in range(n):
        rho2 = x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1]
        near[i] = (rho2 > wall_reach2[i]) | (z_b + radius[i] - x[3 * i + 2] > 0.0) | (touching[i] != 0)
    for i in range(n):
        if not near[i]:
            continue
        r = replica[i]
        rho2 = x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1]
        if rho2 > wall_reach2[i]:
            rho = math.sqrt(rho2)
            overlap = rho + radius[i] - cell_radius
            if overlap > 0.0:
                o0, o1 = x[3 * i] / rho, x[3 * i + 1] / rho
                rate = v[3 * i] * o0 + v[3 * i + 1] * o1
                f = GW_FORCE(overlap, rate, pw)
                per_replica[r, POWER] += (f - GW_FORCE(overlap, 0.0, pw)) * rate
                per_replica[r, ELASTIC] += GW_ENERGY(overlap, pw)
                plus[3 * i] -= f * o0
                plus[3 * i + 1] -= f * o1
                ratio = overlap / radius[i]
                if ratio > worst:
                    worst, out[OUT_KIND], out[OUT_A], out[OUT_B] = ratio, 1.0, i, -1
        if base:
            overlap = z_b + radius[i] - x[3 * i + 2]
            if overlap > 0.0:
                rate = u_b - v[3 * i + 2]
                f = GB_FORCE(overlap, rate, pb)
                per_replica[r, POWER] += (f - GB_FORCE(overlap, 0.0, pb)) * rate
                per_replica[r, ELASTIC] += GB_ENERGY(overlap, pb)
                per_replica[r, BASE_FORCE] += f
                plus[3 * i + 2] += f
                ratio = overlap / radius[i]
                if ratio > worst:
                    worst, out[OUT_KIND], out[OUT_A], out[OUT_B] = ratio, 2.0, i, -1
                log_touch(log, i, t, dt, overlap, v[3 * i + 2], u_b, f)
            elif touching[i]:
                log_end(log, i, t, v[3 * i + 2], u_b)
    for i in range(n):  # the accelerations; plus and minus are zeroed for the next call
        for k in range(3):
            acceleration[3 * i + k] = plus[3 * i + k] * inverse_mass[i]
            plus[3 * i + k] = 0.0
            minus[3 * i + k] = 0.0
        acceleration[3 * i + 2] -= gravity
    out[OUT_WORST] = worst


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def log_touch(log, i, t, dt, overlap, grain_velocity, base_velocity, force):
    """Grain i overlaps the base at time t: open its episode if new, add F u_b dt to its work."""
    touching, opened = log[0], log[1]
    if touching[i] == 0:
        touching[i] = 1
        opened[i, 0] = t
        opened[i, 1] = grain_velocity
        opened[i, 2] = base_velocity
        opened[i, 3] = 0.0
        opened[i, 4] = 0.0
    opened[i, 3] += force * base_velocity * dt
    opened[i, 4] = max(opened[i, 4], overlap)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def log_end(log, i, t, grain_velocity, base_velocity):
    """Grain i's episode ended at time t: append it to the table of ended episodes."""
    touching, opened, grains, table, count = log
    k = count[0]
    grains[k] = i
    table[k, 0] = opened[i, 0]
    table[k, 1] = t
    table[k, 2] = opened[i, 1]
    table[k, 3] = opened[i, 2]
    table[k, 4] = grain_velocity
    table[k, 5] = base_velocity
    table[k, 6] = opened[i, 3]
    table[k, 7] = opened[i, 4]
    count[0] = k + 1
    touching[i] = 0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def moved_too_far(x, reference, axis_limit2):
    """Whether a grain moved along some axis by more than √``axis_limit2`` since the last
    pair build (see ``granflow.geometry.NeighbourList``)."""
    far = 0
    for e in range(x.shape[0]):
        d = x[e] - reference[e]
        far += d * d > axis_limit2  # an integer count vectorises; an early exit would not
    return far > 0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def refresh_pairs(x, far, reference, replica, replicas, cutoff, first, second, counts, cells):
    """Rebuild the pair list if ``far`` (a grain moved too far since the last build) or none
    was built; returns False when the pair arrays are too small (``counts[0]`` then
    holds −(pairs found))."""
    if counts[0] >= 0 and not far:
        return True
    found = build_pairs(x, replica, replicas, cutoff, first, second, cells)
    counts[0] = found
    if found < 0:
        return False
    counts[1] += 1
    for e in range(x.shape[0]):
        reference[e] = x[e]
    return True


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def accumulate(per_replica, u_b, dt, sums):
    """Add this step's base work F u_b dt and dissipated energy P dt (J) to ``sums`` (R, 2)."""
    for r in range(per_replica.shape[0]):
        sums[r, 0] += per_replica[r, BASE_FORCE] * u_b * dt
        sums[r, 1] += per_replica[r, POWER] * dt


@njit(cache=True, error_model="numpy", _nrt=False)
def evaluate(t, dt, x, v, a, z_b, u_b, radius, replica, inverse_mass, gravity, wall_reach2, cell_radius, base, pg, pw,
             pb, reference, axis_limit2, cutoff, first, second, counts, cells, out, per_replica, log, scratch):
    """One force evaluation at (x, v, t) into ``a`` (the integrators' start), refreshing the
    pair list as a step would; ``log`` is written to (give a scratch copy to keep it unchanged).
    Returns False when the pair arrays are too small."""
    plus, minus, near = scratch
    if not refresh_pairs(x, moved_too_far(x, reference, axis_limit2), reference, replica, per_replica.shape[0], cutoff,
                         first, second, counts, cells):
        return False
    forces(t, dt, x, v, z_b, u_b, radius, replica, inverse_mass, gravity, wall_reach2, cell_radius, base, pg, pw, pb,
           first, second, counts[0], a, plus, minus, near, out, per_replica, log)
    return True


@njit(cache=True, error_model="numpy", _nrt=False)
def run_verlet(steps, dt, times, z_b, u_b, x, v, a, radius, replica, inverse_mass, gravity, wall_reach2, cell_radius,
               base, pg, pw, pb, reference, axis_limit2, cutoff, first, second, counts, cells, bound, sums, out,
               per_replica, log, scratch):
    """Advance ``steps`` velocity-Verlet steps (see ``granflow.integrate.verlet``). ``z_b``,
    ``u_b``: base position and velocity at the end of each step. ``sums`` (R, 2) accumulates
    [base work (J), dissipated energy (J)] per replica. ``scratch`` = (v_pred, plus, minus,
    near). Returns the steps done: fewer when the pair arrays overflow (``counts[0]`` <
    0; cannot happen below the overlap bound) or the overlap bound is exceeded
    (``out[OUT_WORST]`` > bound) or the episode log must be drained.

    Each step's closing half kick is applied in the same pass as the next step's opening kick
    and drift (the same operations, in the same order, per element), and the displacement since
    the last pair build is measured in that pass too.
    """
    v_pred, plus, minus, near = scratch
    m = x.shape[0]
    n = radius.shape[0]
    half = 0.5 * dt
    done = steps
    for s in range(steps):
        finish = half if s > 0 else 0.0  # the previous step's closing kick (v + 0.0 a = v)
        far = 0
        for e in range(m):
            speed = v[e] + finish * a[e]
            v_pred[e] = speed + dt * a[e]
            speed += half * a[e]
            v[e] = speed
            position = x[e] + dt * speed
            x[e] = position
            d = position - reference[e]
            far += d * d > axis_limit2  # as moved_too_far
        if not refresh_pairs(x, far > 0, reference, replica, per_replica.shape[0], cutoff, first, second, counts, cells):
            done = s
            break
        forces(times[s], dt, x, v_pred, z_b[s], u_b[s], radius, replica, inverse_mass, gravity, wall_reach2,
               cell_radius, base, pg, pw, pb, first, second, counts[0], a, plus, minus, near, out, per_replica, log)
        accumulate(per_replica, u_b[s], dt, sums)
        if not out[OUT_WORST] <= bound or log[4][0] > log[3].shape[0] - n:  # guard, or the log needs draining
            done = s + 1
            break
    if done > 0:
        for e in range(m):
            v[e] += half * a[e]
    return done


@njit(cache=True, error_model="numpy", _nrt=False)
def run_gear(steps, dt, times, z_b, u_b, r, alpha, pascal, flush_below, x, v, radius, replica, inverse_mass, gravity,
             wall_reach2, cell_radius, base, pg, pw, pb, reference, axis_limit2, cutoff, first, second, counts, cells,
             bound, sums, out, per_replica, log, scratch):
    """Advance ``steps`` Gear predictor–corrector steps on the scaled derivatives ``r``
    (values, 3N) (see ``granflow.integrate.gear``; ``flush_below`` its FLUSH_BELOW); otherwise
    as ``run_verlet``, with ``scratch`` = (velocity, a, plus, minus, near)."""
    velocity, a, plus, minus, near = scratch
    values, m = r.shape[0], r.shape[1]
    n = radius.shape[0]
    for s in range(steps):
        for j in range(values - 1):
            for k in range(j + 1, values):
                c = pascal[k, j]
                for e in range(m):
                    r[j, e] += c * r[k, e]
        for e in range(m):
            x[e] = r[0, e]
            velocity[e] = r[1, e] / dt
        if not refresh_pairs(x, moved_too_far(x, reference, axis_limit2), reference, replica,
                             per_replica.shape[0], cutoff, first, second, counts, cells):
            return s
        forces(times[s], dt, x, velocity, z_b[s], u_b[s], radius, replica, inverse_mass, gravity, wall_reach2,
               cell_radius, base, pg, pw, pb, first, second, counts[0], a, plus, minus, near, out, per_replica, log)
        for e in range(m):
            delta = 0.5 * dt * dt * a[e] - r[2, e]
            for k in range(values):
                value = r[k, e] + alpha[k] * delta
                r[k, e] = 0.0 if abs(value) < flush_below else value  # as granflow.integrate.gear.FLUSH_BELOW
        for e in range(m):
            x[e] = r[0, e]
            v[e] = r[1, e] / dt
        accumulate(per_replica, u_b[s], dt, sums)
        if not out[OUT_WORST] <= bound or log[4][0] > log[3].shape[0] - n:
            return s + 1
    return steps
