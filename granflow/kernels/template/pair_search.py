# Kernel fragment (see granflow/kernels/template/__init__.py): the Verlet pair list.


@njit(cache=True, error_model="numpy", _nrt=False)
def build_pairs(x, radius, skin, replica, replicas, cutoff, first, second, cells, period, origin):
    """Sorted (i < j) pairs of one replica closer than their reach r_i + r_j + ``skin`` (m), by a
    cell list of cells at least ``cutoff`` (the largest pair's reach) wide; returns the number
    of pairs, or −(number needed) when ``first``/``second`` are too small.

    ``cells`` is the search's ``CellList`` scratch; ``start`` bounds the number of cells, which
    are widened beyond ``cutoff`` when the grains spread over more (a cell list stays exact with
    cells at least ``cutoff`` wide). The grains are sorted by cell into a copy of their
    positions and radii (``sort_by_cell``) and searched cell by cell, so that grains searched
    one after the other read the same neighbouring cells' memory (``search_cells``: each
    grain's partners into a run of ``cells.found``, in ranges of cells split over the threads);
    the runs are then laid out in grain order (``lay_out_pairs``). Along an axis with ``period``
    (m) > 0 the cells tile the periodic box from ``origin`` (m) and wrap, and distances are the
    nearest images' (a periodic side is at least twice the cutoff, so no pair is found twice)."""
    sort_by_cell(x, radius, replica, replicas, cutoff, cells, period, origin)
    blocks = cells.block_used.shape[0]
    if not search_cells(cells, skin, period, replicas, blocks) and blocks > 1:
        search_cells(cells, skin, period, replicas, int(1))  # a range's share overflowed: one range, all of it
        # (int(): an integer, not the literal 1, for which numba would compile a second copy)
    return lay_out_pairs(cells, first, second)


@njit(cache=True, error_model="numpy", _nrt=False)
def sort_by_cell(x, radius, replica, replicas, cutoff, cells, period, origin):
    """Bin the grains into cells (``build_pairs``): the sorted grains' first index per cell into
    ``cells.start`` (cell c's grains are ``start[c]`` to ``start[c + 1]`` − 1, in increasing grain
    order; c = ((replica dims_x + cell_x) dims_y + cell_y) dims_z + cell_z) and their indices,
    positions and radii into ``cells.order``, ``cells.sorted_x``, and the cells per axis into
    ``cells.dims``."""
    start, order, bounds, dims, sorted_x = cells.start, cells.order, cells.bounds, cells.dims, cells.sorted_x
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
        if period[k] > 0.0:
            lo[k], extent[k] = origin[k], period[k]
    while True:
        total = replicas
        for k in range(3):
            dims[k] = max(1, int(extent[k] / width)) if period[k] > 0.0 else max(1, int(extent[k] / width) + 1)
            total *= dims[k]
        if total < start.shape[0]:
            break
        width *= 1.26  # about 2^(1/3): halves the cell count
    for c in range(total + 1):
        start[c] = 0
    for i in range(n):
        c = replica[i]
        for k in range(3):
            u = x[3 * i + k] - lo[k]
            if period[k] > 0.0:  # the periodic box's cells, dims[k] of them, each ≥ width
                u = u - period[k] * np.floor(u / period[k])
                c = c * dims[k] + min(dims[k] - 1, int(u * dims[k] / period[k]))
            else:
                c = c * dims[k] + min(dims[k] - 1, int(u / width))
        order[i] = c  # for the fill below
        start[c + 1] += 1
    for c in range(total):
        start[c + 1] += start[c]
    for i in range(n):  # in increasing i: each cell's grains in increasing order
        c = order[i]
        m = start[c]
        start[c] = m + 1
        order[n + m] = i
    for c in range(total, 0, -1):  # the fill advanced each start to the next cell's: shift back
        start[c] = start[c - 1]
    start[0] = 0
    for m in range(n):
        i = order[n + m]
        order[m] = i
        for k in range(3):
            sorted_x[4 * m + k] = x[3 * i + k]
        sorted_x[4 * m + 3] = radius[i]


@njit(**THREADED)
def search_cells(cells, skin, period, replicas, blocks):
    """Every sorted grain's partners (``search_slabs``), in ``blocks`` ranges of slabs (the cells
    of one replica and one x) split over the threads, each range writing its grains' runs into
    its share of ``cells.found`` (in proportion to its grains); ``cells.block_used`` gets each
    range's entries, or −1 when its share overflowed. Returns whether none did (the counts are
    right either way)."""
    start, order, sorted_x, dims, used = cells.start, cells.order, cells.sorted_x, cells.dims, cells.block_used
    found, run_start, pair_start = cells.found, cells.run_start, cells.pair_start  # arrays: numba's threads
    n, capacity = run_start.shape[0], found.shape[0]                          # cannot take the records
    slabs, column = replicas * dims[0], dims[1] * dims[2]
    for block in prange(blocks):
        s0, s1 = block * slabs // blocks, (block + 1) * slabs // blocks
        share = (start[s0 * column] * capacity // max(n, 1), start[s1 * column] * capacity // max(n, 1))
        used[block] = search_slabs((start, dims), (order, sorted_x), (found, run_start, pair_start), skin, period,
                                   (s0, s1), share)
    clean = True
    for block in range(blocks):
        clean = clean and used[block] >= 0
    return clean


@njit(cache=True, error_model="numpy", _nrt=False)
def search_slabs(grid, grains, runs, skin, period, slabs, share):
    """The partners of the sorted grains of slabs ``slabs[0]`` to ``slabs[1]`` − 1, cell by cell:
    ``grid`` = (start, dims), ``grains`` = (order, sorted_x) and ``runs`` = (found, run_start,
    pair_start) of the ``CellList``; each grain i's partners into ``found`` from
    ``run_start[i]`` on, within ``share`` = (first, end) entries, and their count into
    ``pair_start[i + 1]``. Returns the entries used, or −1 when the share overflowed."""
    start, dims = grid
    found, run_start, pair_start = runs
    run, end = share
    for slab in range(slabs[0], slabs[1]):
        r, cx = slab // dims[0], slab % dims[0]
        for cy in range(dims[1]):
            for cz in range(dims[2]):
                c = (slab * dims[1] + cy) * dims[2] + cz
                for m in range(start[c], start[c + 1]):
                    count = 0
                    for dx in range(-1, 2):
                        nx = neighbour_cell(cx + dx, dx, dims[0], PERIODIC_X)
                        for dy in range(-1, 2):
                            ny = neighbour_cell(cy + dy, dy, dims[1], PERIODIC_Y)
                            if nx >= 0 and ny >= 0:
                                count = column_partners(m, grains, (start, ((r * dims[0] + nx) * dims[1] + ny) * dims[2],
                                                        cz, dims[2]), skin, period, (found, run, end), count)
                    i = grains[0][m]
                    run_start[i] = run
                    pair_start[i + 1] = count
                    run += count
    return run - share[0] if run <= end else -1


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def column_partners(m, grains, column, skin, period, out, count):
    """``add_partners`` of sorted grain m from the cells of one column next to its own cell:
    ``column`` = (start, the column's first cell, the grain's cell along z, cells along z);
    returns the new count."""
    start, first_cell, cz, cells_z = column
    if PERIODIC_Z:  # the column's cells one by one: they may wrap
        for dz in range(-1, 2):
            nz = neighbour_cell(cz + dz, dz, cells_z, True)
            if nz >= 0:
                count = add_partners(m, grains, skin, period, (start[first_cell + nz], start[first_cell + nz + 1]),
                                     out, count)
        return count
    # the three cells along z are one run of the sorted grains
    return add_partners(m, grains, skin, period, (start[first_cell + max(cz - 1, 0)],
                                                  start[first_cell + min(cz + 1, cells_z - 1) + 1]), out, count)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def add_partners(m, grains, skin, period, between, out, count):
    """Add the sorted grains ``between[0]`` to ``between[1]`` − 1 of index j > i (grain i is
    sorted grain m; ``grains`` = (order, sorted_x)) closer to grain i than r_i + r_j + ``skin``
    (m) to its run ``out`` = (found, run, end): ``found[run:run + count]``, kept in increasing
    order, not written past ``end`` (its share; the count goes on); returns the new count."""
    order, sorted_x = grains
    found, run, end = out
    i = order[m]
    xi, yi, zi, ri = sorted_x[4 * m], sorted_x[4 * m + 1], sorted_x[4 * m + 2], sorted_x[4 * m + 3]
    for q in range(between[0], between[1]):
        j = order[q]
        if j > i:
            d0, d1, d2 = nearest_images(xi - sorted_x[4 * q], yi - sorted_x[4 * q + 1], zi - sorted_x[4 * q + 2],
                                        period)
            d2 = d0 * d0 + d1 * d1 + d2 * d2
            reach = ri + sorted_x[4 * q + 3] + skin
            if d2 < reach * reach:
                if run + count < end:  # insertion sort: a grain has few partners
                    f = count
                    while f > 0 and found[run + f - 1] > j:
                        found[run + f] = found[run + f - 1]
                        f -= 1
                    found[run + f] = j
                count += 1
    return count


@njit(cache=True, error_model="numpy", _nrt=False)
def lay_out_pairs(cells, first, second):
    """The searched runs (``search_cells``) as the pair list: grain i's pairs (i, its partners
    in increasing order) from ``cells.pair_start[i]`` (made the running sum of the counts) on, in
    ranges of grains split over the threads; returns the number of pairs, or −(number needed)
    when ``first``/``second`` are too small."""
    pair_start = cells.pair_start
    n = pair_start.shape[0] - 1
    pair_start[0] = 0
    for i in range(n):
        pair_start[i + 1] += pair_start[i]
    total = pair_start[n]
    if total > first.shape[0]:
        return -total
    fill_pairs(cells.found, cells.run_start, pair_start, first, second, cells.block_used.shape[0])
    return total


@njit(**THREADED)
def fill_pairs(found, run_start, pair_start, first, second, blocks):
    """Pairs ``pair_start[i]`` to ``pair_start[i + 1]`` − 1 are grain i with its run of ``found``
    (from ``run_start[i]``), in ``blocks`` ranges of grains."""
    n = run_start.shape[0]
    for block in prange(blocks):
        for i in range(block * n // blocks, (block + 1) * n // blocks):
            offset = run_start[i] - pair_start[i]
            for p in range(pair_start[i], pair_start[i + 1]):
                first[p] = i
                second[p] = found[offset + p]


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def pair_displacement(x, i, j, period):
    """x_i − x_j (m) of the flat positions x, between nearest images along the periodic axes of
    ``period`` (m; the header's ``PERIODIC_X``/``_Y``/``_Z`` say which: numba prunes the rest)."""
    return nearest_images(x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2], period)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def nearest_images(d0, d1, d2, period):
    """The displacement (d0, d1, d2) (m) between nearest images along the periodic axes."""
    if PERIODIC_X:
        d0 = minimum_image(d0, period[0])
    if PERIODIC_Y:
        d1 = minimum_image(d1, period[1])
    if PERIODIC_Z:
        d2 = minimum_image(d2, period[2])
    return d0, d1, d2


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def neighbour_cell(c, offset, dims, periodic):
    """The cell index c = (a grain's cell + ``offset``) along one axis of ``dims`` cells, wrapped
    when ``periodic``; −1 when it is outside the grid or, along a periodic axis of fewer than
    three cells, the same cell as an earlier offset (each neighbouring cell is searched once)."""
    if not periodic:
        return c if 0 <= c < dims else -1
    if (offset == -1 and dims < 3) or (offset == 1 and dims < 2):
        return -1
    return (c + dims) % dims


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def moved_too_far(x, reference, axis_limit2):
    """Whether a grain moved along some axis by more than √``axis_limit2`` since the last
    pair build (see ``granflow.geometry.NeighbourList``)."""
    far = 0
    for e in range(reference.shape[0]):  # the positions (x may go on with the rotations)
        d = x[e] - reference[e]
        far += d * d > axis_limit2  # an integer count vectorises; an early exit would not
    return far > 0


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def refresh_pairs(x, far, grains, replicas, constants, pairs):
    """Rebuild the ``PairList`` ``pairs`` (``rebuild_pairs``) if ``far`` (a grain moved too far
    since the last build) or none was built; returns False when its arrays are too small
    (``counts[0]`` then holds −(pairs found))."""
    if pairs.counts[0] >= 0 and not far:
        return True
    return rebuild_pairs(x, grains, replicas, constants, pairs)


@njit(cache=True, error_model="numpy", _nrt=False)
def rebuild_pairs(x, grains, replicas, constants, pairs):
    """``refresh_pairs``' rebuild of the ``PairList`` ``pairs`` at the positions x (flat, m),
    keeping the contact histories of the pairs found again. Not inlined: the entry points
    (``run_verlet``, ``run_gear``) share one compiled copy, where inlined it was compiled into
    each (3–4 s of a frictional kernel's compile time); it runs once in many steps."""
    counts, reference = pairs.counts, pairs.reference
    kept = max(counts[0], 0)
    if GG_FRICTION:
        keep_pairs(pairs, kept)
    found = build_pairs(x, grains.radius, constants.skin, grains.replica, replicas, constants.cutoff, pairs.first,
                        pairs.second, pairs.cells, constants.period, constants.origin)
    counts[0] = found
    if found < 0:
        return False
    if GG_FRICTION:
        carry_history(pairs, kept, found)
    if PARALLEL:
        index_pairs(pairs)
    counts[1] += 1
    for e in range(reference.shape[0]):
        reference[e] = x[e]
    return True


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def keep_pairs(pairs, count):
    """Copy the first ``count`` pairs, their history rows and ``held`` flags into ``pairs.previous``."""
    previous = pairs.previous
    for p in range(count):
        previous.first[p] = pairs.first[p]
        previous.second[p] = pairs.second[p]
        previous.held[p] = pairs.held[p]
        for c in range(pairs.history.shape[1]):
            previous.history[p, c] = pairs.history[p, c]


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def carry_history(pairs, kept, found):
    """Give each of the ``found`` new pairs the history row and ``held`` flag it had among the
    ``kept`` previous ones (zero for a new pair): both lists are sorted, so one merge pass finds
    them."""
    previous = pairs.previous
    q = 0
    for p in range(found):
        i, j = pairs.first[p], pairs.second[p]
        while q < kept and (previous.first[q] < i or (previous.first[q] == i and previous.second[q] < j)):
            q += 1
        same = q < kept and previous.first[q] == i and previous.second[q] == j
        pairs.held[p] = previous.held[q] if same else 0
        for c in range(pairs.history.shape[1]):
            pairs.history[p, c] = previous.history[q, c] if same else 0.0


@njit(cache=True, error_model="numpy", _nrt=False)
def index_pairs(pairs):
    """Fill the ``PairIndex`` of the list's ``counts[0]`` pairs (sorted by first grain): where
    each grain's pairs as the first grain start, and its pairs as the second grain in increasing
    pair order (a counting sort). Also called after a checkpoint is restored."""
    index, count = pairs.index, pairs.counts[0]
    first_start, second_start, by_second = index.first_start, index.second_start, index.by_second
    grains = first_start.shape[0] - 1
    for g in range(grains + 1):
        first_start[g] = 0
        second_start[g] = 0
    for p in range(count):  # counts per grain, shifted by one: the prefix sums are the starts
        first_start[pairs.first[p] + 1] += 1
        second_start[pairs.second[p] + 1] += 1
    for g in range(grains):
        first_start[g + 1] += first_start[g]
        second_start[g + 1] += second_start[g]
    for p in range(count):  # in increasing p, so each grain's list is in pair order
        g = pairs.second[p]
        by_second[second_start[g]] = p
        second_start[g] += 1
    for g in range(grains, 0, -1):  # the fill advanced each start to the next grain's: shift back
        second_start[g] = second_start[g - 1]
    second_start[0] = 0
