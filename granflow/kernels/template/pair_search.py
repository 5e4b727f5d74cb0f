# Kernel fragment (see granflow/kernels/template/__init__.py): the Verlet pair list.


@njit(cache=True, error_model="numpy", _nrt=False)
def build_pairs(x, radius, skin, replica, replicas, cutoff, first, second, cells, period, origin):
    """Sorted (i < j) pairs of one replica closer than their reach r_i + r_j + ``skin`` (m), by a
    cell list of cells at least ``cutoff`` (the largest pair's reach) wide; returns the number
    of pairs, or −(number needed) when ``first``/``second`` are too small.

    ``cells`` is the search's ``CellList`` scratch; ``start`` bounds the number of cells, which
    are widened beyond ``cutoff`` when the grains spread over more (a cell list stays exact with
    cells at least ``cutoff`` wide). The grains are sorted by cell into a copy of their
    positions and radii, so that the search reads each neighbouring column of cells as one run
    of memory. Along an axis with ``period`` (m) > 0 the cells tile the periodic box from
    ``origin`` (m) and wrap, and distances are the nearest images' (a periodic side is at least
    twice the cutoff, so no pair is found twice)."""
    sort_by_cell(x, radius, replica, replicas, cutoff, cells, period, origin)
    cell_of, partners, dims = cells.cell_of, cells.partners, cells.dims
    count = 0
    for i in range(replica.shape[0]):
        found = 0
        for dx in range(-1, 2):
            cx = neighbour_cell(cell_of[3 * i] + dx, dx, dims[0], PERIODIC_X)
            if cx < 0:
                continue
            for dy in range(-1, 2):
                cy = neighbour_cell(cell_of[3 * i + 1] + dy, dy, dims[1], PERIODIC_Y)
                if cy < 0:
                    continue
                column = ((replica[i] * dims[0] + cx) * dims[1] + cy) * dims[2]
                if PERIODIC_Z:  # the column's cells one by one: they may wrap
                    for dz in range(-1, 2):
                        cz = neighbour_cell(cell_of[3 * i + 2] + dz, dz, dims[2], True)
                        if cz >= 0:
                            found = add_partners(i, x, radius, skin, period, cells, column + cz, column + cz + 1,
                                                 found)
                else:  # the three cells along z are one run of the sorted grains
                    cz = cell_of[3 * i + 2]
                    found = add_partners(i, x, radius, skin, period, cells, column + max(cz - 1, 0),
                                         column + min(cz + 1, dims[2] - 1) + 1, found)
        for m in range(found):
            if count < first.shape[0]:
                first[count] = i
                second[count] = partners[m]
            count += 1
    return count if count <= first.shape[0] else -count


@njit(cache=True, error_model="numpy", _nrt=False)
def sort_by_cell(x, radius, replica, replicas, cutoff, cells, period, origin):
    """Bin the grains into cells (``build_pairs``): each grain's cell per axis into
    ``cells.cell_of``, the sorted grains' first index per cell into ``cells.start`` (cell c's
    grains are ``start[c]`` to ``start[c + 1]`` − 1, in increasing grain order) and their
    indices, positions and radii into ``cells.order``, ``cells.sorted_x``, and the cells per axis
    into ``cells.dims``."""
    start, order, cell_of, bounds, dims, sorted_x = cells.start, cells.order, cells.cell_of, cells.bounds, \
        cells.dims, cells.sorted_x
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
        for k in range(3):
            u = x[3 * i + k] - lo[k]
            if period[k] > 0.0:  # the periodic box's cells, dims[k] of them, each ≥ width
                u = u - period[k] * np.floor(u / period[k])
                cell_of[3 * i + k] = min(dims[k] - 1, int(u * dims[k] / period[k]))
            else:
                cell_of[3 * i + k] = min(dims[k] - 1, int(u / width))
        c = ((replica[i] * dims[0] + cell_of[3 * i]) * dims[1] + cell_of[3 * i + 1]) * dims[2] + cell_of[3 * i + 2]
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


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def add_partners(i, x, radius, skin, period, cells, begin, end, found):
    """Add to ``cells.partners`` (its first ``found`` kept in increasing order) the grains j > i
    of cells ``begin`` to ``end`` − 1 closer to grain i than r_i + r_j + ``skin`` (m); returns
    the new count."""
    start, order, sorted_x, partners = cells.start, cells.order, cells.sorted_x, cells.partners
    xi, yi, zi, ri = x[3 * i], x[3 * i + 1], x[3 * i + 2], radius[i]
    for m in range(start[begin], start[end]):
        j = order[m]
        if j > i:
            d0, d1, d2 = nearest_images(xi - sorted_x[4 * m], yi - sorted_x[4 * m + 1], zi - sorted_x[4 * m + 2],
                                        period)
            d2 = d0 * d0 + d1 * d1 + d2 * d2
            reach = ri + sorted_x[4 * m + 3] + skin
            if d2 < reach * reach:
                f = found  # insertion sort: a grain has few partners
                while f > 0 and partners[f - 1] > j:
                    partners[f] = partners[f - 1]
                    f -= 1
                partners[f] = j
                found += 1
    return found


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
    """Rebuild the ``PairList`` ``pairs`` if ``far`` (a grain moved too far since the last
    build) or none was built; returns False when its arrays are too small (``counts[0]`` then
    holds −(pairs found))."""
    counts, reference = pairs.counts, pairs.reference
    if counts[0] >= 0 and not far:
        return True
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
