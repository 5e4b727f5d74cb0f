"""The cell's part of the generated kernel header: its periodic axes and its walls.

Each wall's primitive (``granflow.cells.primitives``) is compiled into the kernel as a contact
law is, and the walls are unrolled in the cell's order into ``mark_near_between`` and
``wall_contacts``, which the template's ``forces`` calls per grain (``wall_contact`` there does
the pair-type's physics). The walls' parameters are data (``Constants.walls``), so cells that
differ only in their sizes share one compiled kernel.
"""
from granflow.cache import source_digest


def cell_header(cell, pair_types):
    """The cell part of the kernel header, for ``cell`` = (walls, periods) and the kernel's
    ``pair_types`` ((tag, pair type), a surface pair type's ``kind`` its index):
    ``PERIODIC_X``/``_Y``/``_Z`` (constants: numba prunes the minimum-image branches of a cell
    without periods), each wall primitive's compiled ``near`` and ``contact``, and the generated
    ``mark_near_between`` (which grains of a range may touch some wall?) and ``wall_contacts``
    (grain i's contact with every wall, in the cell's order, through the template's
    ``wall_contact``). A wall's parameters are row k of ``Constants.walls``."""
    walls, periods = cell
    lines = [f"PERIODIC_{axis} = {period > 0.0}" for axis, period in zip("XYZ", periods)]
    kinds = {pair: k for k, (_, pair) in enumerate(pair_types)}
    slots = {pair: 0 for _, pair in pair_types}
    near, body = [], []
    for k, wall in enumerate(walls):
        cls = wall.primitive
        unpacked = "".join(f", p{k}[{m}]" for m in range(len(cls.parameter_names)))
        shift, speed = ("base_z", "base_u") if wall.moves_with_base else ("0.0", "0.0")
        lines += [f"# wall {k}: {cls.__module__}.{cls.__qualname__}, {wall.pair}, "  # no name: it may hold sizes
                  f"{'moves with the base' if wall.moves_with_base else 'fixed'}, source "
                  f"{source_digest(cls.near, cls.contact)}",
                  f"from {cls.__module__} import {cls.__qualname__} as _W{k}_PRIMITIVE"]
        lines += [f"_W{k}_{name} = njit(cache=True, inline='always', error_model='numpy')(_W{k}_PRIMITIVE.{name})"
                  for name in ("near", "contact")]
        near.append(f"_W{k}_near(px, py, pz, r, {shift}" + "".join(f", w{k}_{m}" for m in range(len(cls.parameter_names)))
                    + ")")
        body += [f"    p{k} = walls[{k}]",
                 f"    if _W{k}_near(px, py, pz, radius, {shift}{unpacked}):",
                 f"        contact = _W{k}_contact(px, py, pz, vx, vy, vz, radius, {shift}, {speed}{unpacked})",
                 "    else:",
                 "        contact = (-1.0, 0.0, 0.0, 0.0, 0.0)",
                 # int(): the wall's indices reach wall_contact as integers, not literals, so the walls of
                 # one pair type and motion share one compiled copy (numba compiles one per literal tuple)
                 f"    worst = wall_contact(contact, ({kinds[wall.pair]}, int({slots[wall.pair]}), int({k}), "
                 f"{wall.moves_with_base}, {speed}, base_u), i, t, grains, v, laws, constants, scratch, totals, log, "
                 "worst)"]
        slots[wall.pair] += 1
    decorator = "@njit(cache=True, inline='always', error_model='numpy', _nrt=False)"
    lines += [decorator, "def mark_near_between(x, radius, touching, base_z, walls, near):",
              '    """near[i]: whether grain i (positions x, flat, m; radii m) may touch some wall or is in',
              '    a base episode (``touching``), for the grains of these arrays (views of a range of',
              '    grains, so that the loop starts at 0: LLVM then vectorises it); the walls\' parameters',
              '    are read once, before the loop."""',
              *(f"    w{k}_{m} = walls[{k}, {m}]" for k, wall in enumerate(walls)
                for m in range(len(wall.primitive.parameter_names))),
              "    for i in range(radius.shape[0]):",
              "        px, py, pz, r = x[3 * i], x[3 * i + 1], x[3 * i + 2], radius[i]",
              f"        near[i] = {' | '.join([*near, '(touching[i] != 0)'])}",
              decorator,
              "def wall_contacts(i, t, base_z, base_u, grains, v, laws, constants, scratch, totals, log, worst):",
              '    """Grain i\'s contact with each wall; returns the largest overlap ratio so far."""',
              "    x, walls, a = grains.position, constants.walls, 3 * i",
              "    px, py, pz, vx, vy, vz, radius = x[a], x[a + 1], x[a + 2], v[a], v[a + 1], v[a + 2], "
              "grains.radius[i]",
              *body,
              "    return worst"]
    return lines
