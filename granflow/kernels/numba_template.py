"""Source text of the compiled step kernel (numba); not imported as a module.

``granflow.kernels.numba_backend`` writes this text, after a header that binds the three pair
types' contact-law functions, into one generated module per combination of laws, and imports
it. Numba caches each generated module's compiled code on disk (``cache=True``), so a second
run with the same laws pays no compilation. The header defines, for each pair type PT in
GG (grain–grain), GW (grain–wall), GB (grain–base)::

    PT_FORCE(overlap, rate, parameters) -> force (N)        # the law's normal_force, clipped
    PT_ENERGY(overlap, parameters) -> energy (J)            # the law's elastic_energy

Every arithmetic step below mirrors ``granflow.kernels.numpy_forces`` in the same order, so the
two backends agree to rounding; per-grain pair forces are summed in the same (sorted) pair order
into separate "first" and "second" sums, as ``np.bincount`` does.
"""
import math

import numpy as np
from numba import njit

@njit(cache=True, error_model="numpy")
def build_pairs(x, cutoff, first, second):
    """Sorted (i < j) pairs closer than ``cutoff`` (m) by a cell list; returns the number of
    pairs, or −(number needed) when ``first``/``second`` are too small."""
    n = x.shape[0]
    lo = np.empty(3)
    dims = np.empty(3, dtype=np.int64)
    for k in range(3):
        lo[k] = x[0, k]
        hi = x[0, k]
        for i in range(1, n):
            lo[k] = min(lo[k], x[i, k])
            hi = max(hi, x[i, k])
        dims[k] = max(1, int((hi - lo[k]) / cutoff) + 1)
    cells = dims[0] * dims[1] * dims[2]
    head = np.full(cells, -1, dtype=np.int64)
    following = np.full(n, -1, dtype=np.int64)
    cell_of = np.empty((n, 3), dtype=np.int64)
    for i in range(n - 1, -1, -1):  # each cell's list then runs in increasing grain order
        for k in range(3):
            cell_of[i, k] = min(dims[k] - 1, int((x[i, k] - lo[k]) / cutoff))
        c = (cell_of[i, 0] * dims[1] + cell_of[i, 1]) * dims[2] + cell_of[i, 2]
        following[i] = head[c]
        head[c] = i
    cutoff2 = cutoff * cutoff
    count = 0
    partners = np.empty(n, dtype=np.int64)
    for i in range(n):
        found = 0
        for dx in range(-1, 2):
            cx = cell_of[i, 0] + dx
            if cx < 0 or cx >= dims[0]:
                continue
            for dy in range(-1, 2):
                cy = cell_of[i, 1] + dy
                if cy < 0 or cy >= dims[1]:
                    continue
                for dz in range(-1, 2):
                    cz = cell_of[i, 2] + dz
                    if cz < 0 or cz >= dims[2]:
                        continue
                    j = head[(cx * dims[1] + cy) * dims[2] + cz]
                    while j >= 0:
                        if j > i:
                            d2 = 0.0
                            for k in range(3):
                                d = x[i, k] - x[j, k]
                                d2 += d * d
                            if d2 < cutoff2:
                                partners[found] = j
                                found += 1
                        j = following[j]
        partners[:found].sort()
        for m in range(found):
            if count < first.shape[0]:
                first[count] = i
                second[count] = partners[m]
            count += 1
    return count if count <= first.shape[0] else -count


@njit(cache=True, error_model="numpy")
def forces(t, dt, x, v, z_b, u_b, radius, inverse_mass, gravity, cell_radius, side_wall, base, pg, pw, pb,
           first, second, pair_count, acceleration, base_force, plus, minus, out, log):
    """Accelerations (m/s²) at time t into ``acceleration``; per-grain base force (N) into
    ``base_force``; grain–base episodes into ``log`` = (touching, open, grain, table, count), the
    arrays of ``granflow.kernels.base_contacts.BaseContactLog``, updated as its ``record`` does;
    ``out`` = [dissipation power (W), elastic energy (J), largest overlap / radius, kind, a, b,
    total base force (N)] where kind (0 pair, 1 wall, 2 base) and a, b name the contact with
    that overlap."""
    n = x.shape[0]
    dissipation = 0.0
    elastic = 0.0
    worst = 0.0
    base_total = 0.0
    out[3] = -1.0
    plus[:, :] = 0.0
    minus[:, :] = 0.0
    for p in range(pair_count):
        i = first[p]
        j = second[p]
        d0 = x[i, 0] - x[j, 0]
        d1 = x[i, 1] - x[j, 1]
        d2 = x[i, 2] - x[j, 2]
        dist = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        overlap = radius[i] + radius[j] - dist
        if overlap > 0.0:
            n0, n1, n2 = d0 / dist, d1 / dist, d2 / dist
            rate = -((v[i, 0] - v[j, 0]) * n0 + (v[i, 1] - v[j, 1]) * n1 + (v[i, 2] - v[j, 2]) * n2)
            f = GG_FORCE(overlap, rate, pg)
            dissipation += (f - GG_FORCE(overlap, 0.0, pg)) * rate
            elastic += GG_ENERGY(overlap, pg)
            plus[i, 0] += f * n0
            plus[i, 1] += f * n1
            plus[i, 2] += f * n2
            minus[j, 0] += f * n0
            minus[j, 1] += f * n1
            minus[j, 2] += f * n2
            ratio = overlap / min(radius[i], radius[j])
            if ratio > worst:
                worst, out[3], out[4], out[5] = ratio, 0.0, i, j
    for i in range(n):
        f0 = 0.0 + (plus[i, 0] - minus[i, 0])
        f1 = 0.0 + (plus[i, 1] - minus[i, 1])
        f2 = 0.0 + (plus[i, 2] - minus[i, 2])
        rho2 = x[i, 0] * x[i, 0] + x[i, 1] * x[i, 1]
        reach = cell_radius - radius[i]
        if side_wall and (reach <= 0.0 or rho2 > reach * reach):  # cheap test before the sqrt
            rho = math.sqrt(rho2)
            overlap = rho + radius[i] - cell_radius
            if overlap > 0.0:
                o0, o1 = x[i, 0] / rho, x[i, 1] / rho
                rate = v[i, 0] * o0 + v[i, 1] * o1
                f = GW_FORCE(overlap, rate, pw)
                dissipation += (f - GW_FORCE(overlap, 0.0, pw)) * rate
                elastic += GW_ENERGY(overlap, pw)
                f0 -= f * o0
                f1 -= f * o1
                ratio = overlap / radius[i]
                if ratio > worst:
                    worst, out[3], out[4], out[5] = ratio, 1.0, i, -1
        base_force[i] = 0.0
        if base:
            overlap = z_b + radius[i] - x[i, 2]
            if overlap > 0.0:
                rate = u_b - v[i, 2]
                f = GB_FORCE(overlap, rate, pb)
                dissipation += (f - GB_FORCE(overlap, 0.0, pb)) * rate
                elastic += GB_ENERGY(overlap, pb)
                base_force[i] = f
                base_total += f
                f2 += f
                ratio = overlap / radius[i]
                if ratio > worst:
                    worst, out[3], out[4], out[5] = ratio, 2.0, i, -1
                log_touch(log, i, t, dt, overlap, v[i, 2], u_b, f)
            elif log[0][i]:
                log_end(log, i, t, v[i, 2], u_b)
        acceleration[i, 0] = f0 * inverse_mass[i]
        acceleration[i, 1] = f1 * inverse_mass[i]
        acceleration[i, 2] = f2 * inverse_mass[i] - gravity
    out[0] = dissipation
    out[1] = elastic
    out[2] = worst
    out[6] = base_total


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
def largest_displacement2(x, reference):
    """The largest squared distance (m²) of a grain from its position at the last pair build."""
    moved = 0.0
    for i in range(x.shape[0]):
        d2 = 0.0
        for k in range(3):
            d = x[i, k] - reference[i, k]
            d2 += d * d
        moved = max(moved, d2)
    return moved


@njit(cache=True, error_model="numpy")
def refresh_pairs(x, moved2, reference, half_skin2, cutoff, first, second, counts):
    """Rebuild the pair list if a grain moved more than skin/2 (``moved2`` > (skin/2)²) since
    the last build; returns False when the pair arrays are too small (``counts[0]`` then holds
    −(pairs found))."""
    if counts[0] >= 0 and moved2 <= half_skin2:
        return True
    found = build_pairs(x, cutoff, first, second)
    counts[0] = found
    if found < 0:
        return False
    counts[1] += 1
    reference[:, :] = x
    return True


@njit(cache=True, error_model="numpy")
def run_verlet(steps, dt, times, z_b, u_b, x, v, a, radius, inverse_mass, gravity, cell_radius, side_wall,
               base, pg, pw, pb, reference, half_skin2, cutoff, first, second, counts, bound, sums, out, log):
    """Advance ``steps`` velocity-Verlet steps (see ``granflow.integrate.verlet``). ``z_b``,
    ``u_b``: base position and velocity at the end of each step. ``sums`` accumulates
    [base work (J), dissipated energy (J)]. Returns the steps done: fewer when the pair arrays
    overflow (``counts[0]`` < 0; cannot happen below the overlap bound) or the overlap bound is
    exceeded (``out[2]`` > bound) or the episode log must be drained.

    Each step's closing half kick is applied in the same pass as the next step's opening kick
    and drift (the same operations, in the same order, per element), and the displacement since
    the last pair build is measured in that pass too.
    """
    n = x.shape[0]
    v_pred = np.empty_like(v)
    base_force = np.empty(n)
    plus = np.empty_like(x)
    minus = np.empty_like(x)
    half = 0.5 * dt
    done = steps
    for s in range(steps):
        finish = half if s > 0 else 0.0  # the previous step's closing kick (v + 0.0 a = v)
        moved2 = 0.0
        for i in range(n):
            d2 = 0.0
            for k in range(3):
                v[i, k] += finish * a[i, k]
                v_pred[i, k] = v[i, k] + dt * a[i, k]
                v[i, k] += half * a[i, k]
                x[i, k] += dt * v[i, k]
                d = x[i, k] - reference[i, k]
                d2 += d * d
            moved2 = max(moved2, d2)
        if not refresh_pairs(x, moved2, reference, half_skin2, cutoff, first, second, counts):
            done = s
            break
        forces(times[s], dt, x, v_pred, z_b[s], u_b[s], radius, inverse_mass, gravity, cell_radius, side_wall, base,
               pg, pw, pb, first, second, counts[0], a, base_force, plus, minus, out, log)
        sums[0] += out[6] * u_b[s] * dt
        sums[1] += out[0] * dt
        if not out[2] <= bound or log[4][0] > log[3].shape[0] - n:  # guard, or the log needs draining
            done = s + 1
            break
    if done > 0:
        for i in range(n):
            for k in range(3):
                v[i, k] += half * a[i, k]
    return done


@njit(cache=True, error_model="numpy")
def run_gear(steps, dt, times, z_b, u_b, r, alpha, pascal, flush_below, x, v, radius, inverse_mass, gravity,
             cell_radius, side_wall, base, pg, pw, pb, reference, half_skin2, cutoff, first, second, counts, bound,
             sums, out, log):
    """Advance ``steps`` Gear predictor–corrector steps on the scaled derivatives ``r``
    (values, N, 3) (see ``granflow.integrate.gear``; ``flush_below`` its FLUSH_BELOW); otherwise as
    ``run_verlet``."""
    values, n = r.shape[0], r.shape[1]
    a = np.empty((n, 3))
    velocity = np.empty((n, 3))
    base_force = np.empty(n)
    plus = np.empty_like(a)
    minus = np.empty_like(a)
    for s in range(steps):
        for j in range(values - 1):
            for m in range(j + 1, values):
                c = pascal[m, j]
                for i in range(n):
                    for k in range(3):
                        r[j, i, k] += c * r[m, i, k]
        for i in range(n):
            for k in range(3):
                x[i, k] = r[0, i, k]
                velocity[i, k] = r[1, i, k] / dt
        if not refresh_pairs(x, largest_displacement2(x, reference), reference, half_skin2, cutoff, first, second,
                             counts):
            return s
        forces(times[s], dt, x, velocity, z_b[s], u_b[s], radius, inverse_mass, gravity, cell_radius, side_wall,
               base, pg, pw, pb, first, second, counts[0], a, base_force, plus, minus, out, log)
        for i in range(n):
            for k in range(3):
                delta = 0.5 * dt * dt * a[i, k] - r[2, i, k]
                for m in range(values):
                    r[m, i, k] += alpha[m] * delta
                    if abs(r[m, i, k]) < flush_below:  # as granflow.integrate.gear.FLUSH_BELOW
                        r[m, i, k] = 0.0
        for i in range(n):
            for k in range(3):
                x[i, k] = r[0, i, k]
                v[i, k] = r[1, i, k] / dt
        sums[0] += out[6] * u_b[s] * dt
        sums[1] += out[0] * dt
        if not out[2] <= bound or log[4][0] > log[3].shape[0] - n:
            return s + 1
    return steps
