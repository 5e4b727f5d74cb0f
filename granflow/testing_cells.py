"""The conformance checks of cells and wall primitives (``granflow.cells``): ``check_cell`` and
``check_wall_primitive``, public in ``granflow.testing``. A primitive is probed as both backends call
it: on arrays of grains (the numpy reference) and on floats, one grain at a time (the kernel)."""
import contextlib
import importlib.util
import math
import re

import attrs
import numpy as np

from granflow.testing_common import ConformanceError, check_numba, close, evaluate

CELL_CHECKS = ("fields", "walls", "base_area", "insertion", "lateral", "periods", "to_dict")
"""The cell checks, in the order ``check_cell`` runs them (each wall's primitive's between lateral and periods)."""
PRIMITIVE_CHECKS = ("primitive", "elementwise", "contact", "near", "normal", "shift", "rate", "numba")
"""The wall-primitive checks, in the order ``check_wall_primitive`` runs them."""
_SEED, _SCALAR_CALLS, _DRAWS = 16, 300, 100  # the samples' seed; grains also called one by one; draws per radius
_RADII = (0.25, 1.5)  # the sampled grains' radii, as shares of ``radius``
_KEPT = (0.5, 1e-2, 1e-4, 1e-6)  # touching grains are also moved along n until they keep these shares of δ
_MISS, _STEP, _INSIDE = 1e-9, 1e-5, 1e-3  # grain radii: a near miss's overlap; difference steps; least δ differentiated
_COLUMN_GRAINS, _PACKING = 20, 0.3  # an open cell is sampled over the column of 20 grains at solid fraction 0.3


@attrs.frozen
class _Grains:
    """Sampled grains: centres ``x`` (m), velocities ``v`` (m/s), radii, the wall's shift (m) and speed."""

    x: np.ndarray
    v: np.ndarray
    radius: np.ndarray
    shift: np.ndarray
    speed: np.ndarray

    def take(self, index):
        return _Grains(*(a[index] for a in attrs.astuple(self, recurse=False)))

    def join(self, other):
        return _Grains(*map(np.concatenate, zip(attrs.astuple(self, recurse=False), attrs.astuple(other, recurse=False))))

    def describe(self, k):
        return f"a grain of radius {self.radius[k]:.6g} m at {_vector(self.x[k])} m, the wall shifted {self.shift[k]:.6g} m"


def _sample(rng, centres, radius, velocity, stroke):
    n = len(centres)
    return _Grains(np.asarray(centres, dtype=float), velocity * rng.normal(size=(n, 3)),
                   radius * rng.uniform(*_RADII, n), stroke * rng.random(n), velocity * rng.uniform(-1.0, 1.0, n))


def _vector(values):
    return "(" + ", ".join(f"{float(v):.9g}" if _is_number(v) else repr(v) for v in values) + ")"


def _is_number(value):
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _finite(values, least=-math.inf):
    return all(_is_number(v) and math.isfinite(v) and v >= least for v in values)


def _require(check, ok, message):
    """A ConformanceError of ``check``, ``message(k)``, at the first k where ``ok`` is false."""
    bad = ~np.asarray(ok, dtype=bool)
    if bad.any():
        raise ConformanceError(check, message(int(np.argmax(bad))))


def _value(check, get, hint=""):
    try:
        return get()
    except Exception as exc:  # (numba's typing and lowering errors, too, have no common public base)
        reason = " ".join(line.strip() for line in re.sub(r"\x1b\[[0-9;]*m", "", str(exc)).splitlines()[:3]
                          if line.strip())  # three lines, without numba's colours
        raise ConformanceError(check, f"{type(exc).__name__}: {reason}{hint}") from None


def check_wall_primitive(cls, parameters, region, radius=2.3e-3, velocity=0.54, stroke=None, samples=4000,
                         numba=None):
    """Check a wall primitive class with ``parameters`` (in its ``parameter_names`` order) against
    the contract of ``granflow.cells.primitives`` on ``samples`` grains: centres uniform in the box
    ``region`` = ((x0, y0, z0), (x1, y1, z1)) (m), which the wall must cross, radii 0.25 to 1.5
    ``radius`` (m), velocities of scale ``velocity`` (m/s), the wall shifted by 0 to ``stroke`` (m,
    default ``radius``) moving at ±velocity; touching grains are also moved along the normal until
    they barely touch. ``numba`` as for ``check_contact_law``. The checks (``PRIMITIVE_CHECKS``, in
    full in docs/plugins.md): primitive (the class, name, parameter_names, parameters), elementwise
    (on arrays as on floats: a bool, five numbers), contact (some grain touches; finite there), near
    (true wherever δ > 1e-9 radii), normal (a unit vector equal to −∇δ), shift (the wall moves
    rigidly by shift at speed along +z), rate (dδ/dt), numba (importable by name, compiles, agrees).
    """
    low, high = _value("primitive", lambda: np.asarray(region, dtype=float).reshape(2, 3),
                       f" (region must be ((x0, y0, z0), (x1, y1, z1)), got {region!r})")
    rng = np.random.default_rng(_SEED)
    grains = _sample(rng, rng.uniform(low, high, (samples, 3)), radius, velocity, radius if stroke is None else stroke)
    parameters = _check_primitive(cls, tuple(parameters), grains)
    if numba is not False:
        _check_primitive_numba(cls, [(parameters, grains)], numba is True)


def check_cell(cell, radius=2.3e-3, velocity=0.54, stroke=None, registry=None, samples=4000, numba=None):
    """Check a cell instance against the contract of ``granflow.cells.base``, and each wall's
    primitive with its parameters (``check_wall_primitive``'s checks, naming the wall) on
    ``samples`` grains in and around the cell (drawn by ``lateral`` at the insertion's heights,
    scattered by two radii). ``radius`` (m), ``velocity`` (m/s): the grains'; ``stroke`` (m): the
    top of the base's stroke (default ``radius``, 0 without a base); ``registry``: the one
    ``to_dict`` is rebuilt through (default the global one). The checks (``CELL_CHECKS``; in full in
    docs/plugins.md): fields (a frozen attrs Cell with an identifier name), walls (``Wall``s of
    known pair types and primitives, parameters as their ``parameter_names``, at most one grain_base
    wall, which moves with the base; no grain_wall wall moves), base_area (> 0 with a base),
    insertion (``check`` takes grains of ``radius``; ``insertion_height`` and ``column_height``
    leave them room), lateral (grains drawn overlap no wall), then the walls', periods (≥ 0; drawn
    centres in the periodic box; no wall depends on a periodic axis), to_dict (rebuilt by
    ``build_component``).
    """
    from granflow.cells import Cell

    cls = type(cell)
    _require("fields", isinstance(cell, Cell) and attrs.has(cls) and isinstance(getattr(cls, "name", None), str)
             and cls.name.isidentifier(), lambda _: f"{cls.__name__} must subclass granflow.cells.Cell, be an attrs "
                                                    f"class (@attrs.frozen) and have an identifier name")
    for field in [f.name for f in attrs.fields(cls) if f.init][:1]:
        with contextlib.suppress(attrs.exceptions.FrozenInstanceError):
            setattr(cell, field, getattr(cell, field))
            raise ConformanceError("fields", f"{cls.__name__} is not frozen (use @attrs.frozen)")
    if stroke is None:
        stroke = radius if any(wall.pair == "grain_base" for wall in _check_walls(cell, 0.0)) else 0.0
    walls = _check_walls(cell, stroke)
    if any(wall.pair == "grain_base" for wall in walls):
        area = _value("base_area", lambda: cell.base_area)
        _require("base_area", _finite([area], 0.0) and area > 0.0,
                 lambda _: f"a cell with a base needs a finite base_area > 0, got {area!r} m2")
    heights = _check_insertion(cell, radius, stroke)
    rng = np.random.default_rng(_SEED)
    drawn = _check_lateral(cell, walls, radius, stroke, heights, rng)
    _, draw = cell.lateral(radius)
    centres = np.column_stack([[draw(radius, rng) for _ in range(samples)],
                               rng.uniform(heights[0] - 3.0 * radius, heights[1] + 3.0 * radius, samples)])
    grains = _sample(rng, centres + rng.normal(scale=2.0 * radius, size=(samples, 3)), radius, velocity, stroke)
    probed = {}
    for wall in walls:
        parameters = _on_wall(wall, _check_primitive, wall.primitive, wall.parameters, grains)
        probed.setdefault(wall.primitive, (wall, []))[1].append((parameters, grains))
    for primitive, (wall, cases) in probed.items() if numba is not False else ():
        _on_wall(wall, _check_primitive_numba, primitive, cases, numba is True)
    _check_periods(cell, walls, grains, drawn, radius)
    _check_to_dict(cell, registry)


def _on_wall(wall, check, *args):
    """``check(*args)``, a ConformanceError's message prefixed by the wall and its primitive."""
    try:
        return check(*args)
    except ConformanceError as exc:
        raise ConformanceError(exc.check, f"{wall.name} ({getattr(wall.primitive, '__qualname__', wall.primitive)}"
                                          f"{tuple(wall.parameters)}): {str(exc)[len(exc.check) + 2:]}") from None


def _check_primitive(cls, parameters, grains):
    """The primitive checks but numba; returns the parameters as floats."""
    from granflow.cells import WallPrimitive

    name, names = getattr(cls, "name", None), getattr(cls, "parameter_names", None)
    _require("primitive", isinstance(cls, type) and issubclass(cls, WallPrimitive),
             lambda _: f"{cls!r} is not a subclass of granflow.cells.WallPrimitive")
    _require("primitive", isinstance(name, str) and name.isidentifier() and isinstance(names, tuple) and _finite(
        parameters) and len(set(names)) == len(names) == len(parameters) and all(str(n).isidentifier() for n in names),
             lambda _: f"{cls.__name__} needs an identifier name, distinct identifiers parameter_names (a tuple) and "
                       f"as many finite parameters, got {name!r}, {names!r} and {parameters!r}")
    parameters = tuple(map(float, parameters))
    _check_elementwise(cls, parameters, grains)
    contact = _evaluate(cls, "contact", grains, parameters)[1]
    touching = contact[0] > 0.0
    _require("contact", touching.any(), lambda _: f"none of {len(grains.radius)} sampled grains touches the wall "
                                                  f"(overlap > 0): it lies outside the region, or never touches")
    _require("contact", ~touching | np.isfinite(contact).all(axis=0),
             lambda k: f"{grains.describe(k)} touches the wall but contact gives {_vector(contact[:, k])}")
    moved, overlap, normal = grains.take(touching), contact[0, touching], contact[1:4, touching].T
    for share in _KEPT:  # grains that barely touch: where a near test a little too strict misses contacts
        grains = grains.join(attrs.evolve(moved, x=moved.x + (1.0 - share) * overlap[:, None] * normal))
    near, contact = _evaluate(cls, "near", grains, parameters)
    _require("near", near | ~(contact[0] > _MISS * grains.radius),
             lambda k: f"near is false for {grains.describe(k)}, which contact says overlaps the wall by "
                       f"{contact[0, k]:.6g} m: the kernels would miss the contact (near must be true where δ > 0)")
    touching = (contact[0] > 0.0) & (contact[0] <= grains.radius)  # the normal and the motion: up to δ = r
    for check in (_check_normal, _check_motion):
        check(cls, parameters, grains.take(touching), contact[:, touching])
    return parameters


def _evaluate(cls, check, grains, parameters):
    """(near, contact) of the grains on arrays: booleans (N,) and (overlap, n0, n1, n2, rate), (5, N)."""
    x, v, n = grains.x, grains.v, len(grains.radius)
    near = np.asarray(evaluate(check, cls.near, x[:, 0], x[:, 1], x[:, 2], grains.radius, grains.shift, *parameters))
    _require("elementwise", near.dtype == bool and near.ndim <= 1 and near.size in (1, n),
             lambda _: f"near on arrays of {n} grains must give as many booleans (the kernel joins the walls' tests "
                       f"with |), got {near.dtype} of shape {near.shape}")
    result = evaluate(check, cls.contact, x[:, 0], x[:, 1], x[:, 2], v[:, 0], v[:, 1], v[:, 2], grains.radius,
                      grains.shift, grains.speed, *parameters)
    _require("elementwise", isinstance(result, tuple) and len(result) == 5,
             lambda _: f"contact must return the tuple (overlap, n0, n1, n2, rate), got {type(result).__name__}")
    return np.broadcast_to(near, (n,)), _value("elementwise", lambda: np.stack([np.broadcast_to(
        np.asarray(c, dtype=float), (n,)) for c in result]), f" (contact on arrays of {n} grains, components of shapes "
                                                             f"{[np.shape(c) for c in result]})")


def _overlap(cls, grains, parameters, check, **changes):
    return _evaluate(cls, check, attrs.evolve(grains, **changes), parameters)[1][0]


def _check_elementwise(cls, parameters, grains):
    near, contact = _evaluate(cls, "elementwise", grains, parameters)
    floats = np.column_stack([grains.x, grains.v, grains.radius, grains.shift, grains.speed])[:_SCALAR_CALLS]
    p = tuple(map(np.float64, parameters))
    for k, (x, y, z, vx, vy, vz, r, shift, speed) in enumerate(floats):
        single = evaluate("elementwise", cls.near, x, y, z, r, shift, *p)
        result = evaluate("elementwise", cls.contact, x, y, z, vx, vy, vz, r, shift, speed, *p)
        _require("elementwise", np.ndim(single) == 0 and np.asarray(single).dtype == bool and isinstance(result, tuple)
                 and len(result) == 5 and all(np.ndim(c) == 0 for c in result),
                 lambda _: f"on floats near must give a bool and contact five numbers, got {single!r} and {result!r}")
        _require("elementwise", bool(single) == near[k]
                 and close(np.array(result, dtype=float), contact[:, k], 1e-12).all(),
                 lambda _: f"for {grains.describe(k)}, float calls give near {bool(single)}, contact {_vector(result)}"
                           f"; arrays near {near[k]}, contact {_vector(contact[:, k])} (a grain's contact must depend "
                           f"on that grain only)")


def _check_normal(cls, parameters, grains, contact):
    length = np.linalg.norm(contact[1:4], axis=0)
    _require("normal", np.abs(length - 1.0) <= 1e-9,
             lambda k: f"for {grains.describe(k)} (overlap {contact[0, k]:.6g} m) the normal "
                       f"{_vector(contact[1:4, k])} has length {length[k]:.12g}, expected 1")
    inside = contact[0] > _INSIDE * grains.radius
    grains, contact, h = grains.take(inside), contact[:, inside], _STEP * grains.radius[inside]
    gradient = np.array([[_overlap(cls, grains, parameters, "normal", x=grains.x + sign * h[:, None] * np.eye(3)[axis])
                          for sign in (1.0, -1.0)] for axis in range(3)])
    gradient = (gradient[:, 0] - gradient[:, 1]) / (2.0 * h)
    _require("normal", (np.abs(gradient + contact[1:4]) <= 1e-6).all(axis=0),
             lambda k: f"for {grains.describe(k)} (overlap {contact[0, k]:.6g} m) the normal is "
                       f"{_vector(contact[1:4, k])} but the overlap falls fastest along {_vector(-gradient[:, k])} "
                       f"(−∇δ): the normal must point from the wall into the grain, δ falling at rate 1 along it")


def _check_motion(cls, parameters, grains, contact):
    """The shift and rate checks."""
    up, zero = np.array([0.0, 0.0, 1.0]), np.zeros(len(grains.radius))
    still = attrs.evolve(grains, x=grains.x - np.outer(grains.shift, up), v=grains.v - np.outer(grains.speed, up),
                         shift=zero, speed=zero)
    reference = _evaluate(cls, "shift", still, parameters)[1]
    speeds = np.linalg.norm(grains.v, axis=1) + np.abs(grains.speed)
    _require("shift", (np.abs(contact - reference) <= 1e-9 * np.stack([grains.radius, *[zero + 1.0] * 3, speeds]))
             .all(axis=0), lambda k: f"{grains.describe(k)}, the wall at {grains.speed[k]:.6g} m/s, has the contact "
                                     f"{_vector(contact[:, k])}; {grains.shift[k]:.6g} m lower and "
                                     f"{grains.speed[k]:.6g} m/s slower against the wall at rest "
                                     f"{_vector(reference[:, k])}: a wall must move rigidly by shift at speed along +z")
    inside = contact[0] > _INSIDE * grains.radius
    grains, contact, speeds = grains.take(inside), contact[:, inside], speeds[inside]
    tau = _STEP * grains.radius / speeds
    ahead, behind = (_overlap(cls, grains, parameters, "rate", x=grains.x + sign * tau[:, None] * grains.v,
                              shift=grains.shift + sign * tau * grains.speed) for sign in (1.0, -1.0))
    change = (ahead - behind) / (2.0 * tau)
    _require("rate", np.abs(change - contact[4]) <= 1e-6 * speeds,
             lambda k: f"for {grains.describe(k)}, moving at {_vector(grains.v[k])} m/s, the wall at "
                       f"{grains.speed[k]:.6g} m/s, contact gives the rate {contact[4, k]:.9g} m/s but the overlap "
                       f"changes at {change[k]:.9g} m/s"
                       f"{' (the opposite sign)' if abs(change[k] + contact[4, k]) <= 1e-6 * speeds[k] else ''}: the "
                       f"rate must be dδ/dt (positive while they approach)")


def _check_primitive_numba(cls, cases, required):
    """The numba check of ``cls`` at a few of the grains of ``cases``, (parameters, grains) pairs."""
    near, contact = [], []
    for parameters, g in cases:
        touching = _overlap(cls, g, parameters, "numba") > 0.0
        for k in [*np.flatnonzero(touching)[:2], *np.flatnonzero(~touching)[:1]]:
            near.append((*g.x[k], g.radius[k], g.shift[k], *parameters))
            contact.append((*g.x[k], *g.v[k], g.radius[k], g.shift[k], g.speed[k], *parameters))
    check_numba(cls, {cls.near: near}, (), required, stacklevel=4)  # importable by name; near compiles, agrees
    if importlib.util.find_spec("numba") is None:  # check_numba has warned (or failed, when required)
        return
    import numba
    compiled = numba.njit(error_model="numpy", _nrt=False)(cls.contact)  # as check_numba and the kernel compile
    for point in contact:
        fast = _value("numba", lambda: compiled(*map(float, point)), " (contact does not compile with numba.njit)")
        reference = evaluate("numba", cls.contact, *map(np.float64, point))
        _require("numba", close(np.array(fast, dtype=float), np.array(reference, dtype=float), 1e-12).all(),
                 lambda _: f"compiled contact{_vector(point)} = {fast!r}, numpy gives {reference!r}")


def _check_walls(cell, stroke):
    from granflow.cells import SURFACE_PAIR_TYPES, Wall, WallPrimitive

    walls = _value("walls", lambda: cell.walls(stroke))
    _require("walls", isinstance(walls, tuple) and all(isinstance(wall, Wall) for wall in walls),
             lambda _: f"walls({stroke:g}) must be a tuple of granflow.cells.Wall, got {walls!r}")
    for wall in walls:
        names = getattr(wall.primitive, "parameter_names", ())
        for ok, problem in (
                (isinstance(wall.name, str) and wall.name and "\n" not in wall.name,
                 "its name must be one line (messages and the kernel's source name the wall)"),
                (wall.pair in SURFACE_PAIR_TYPES, f"its pair type must be one of {', '.join(SURFACE_PAIR_TYPES)}"),
                (isinstance(wall.primitive, type) and issubclass(wall.primitive, WallPrimitive),
                 "its primitive must be a subclass of granflow.cells.WallPrimitive"),
                (isinstance(wall.parameters, tuple) and len(wall.parameters) == len(names) and _finite(wall.parameters),
                 f"its primitive takes {len(names)} finite numbers {names}"),
                (wall.moves_with_base in (True, False) and (wall.pair == "grain_lid" or wall.moves_with_base
                                                              == (wall.pair == "grain_base")),
                 "moves_with_base must be True for the grain_base wall (its work is F u_b), False for a grain_wall "
                 "wall (the energy balance counts the work of the base and of a lid only)")):
            _require("walls", ok, lambda _: f"{wall!r}: {problem}")
    bases = [wall.name for wall in walls if wall.pair == "grain_base"]
    _require("walls", len(bases) <= 1, lambda _: f"at most one wall may be of pair type grain_base, got {bases}")
    present = tuple(pair for pair in SURFACE_PAIR_TYPES if any(wall.pair == pair for wall in walls))
    pairs = _value("walls", lambda: tuple(cell.pair_types(stroke)))
    _require("walls", pairs == present, lambda _: f"pair_types({stroke:g}) = {pairs}, the walls' are {present}")
    return walls


def _check_insertion(cell, radius, stroke):
    """The insertion check; the heights (m) of centres of grains of ``radius``, as ``insert_grains`` has them."""
    _value("insertion", lambda: cell.check(radius, 2.1 * radius, "grains.radius"),
           f" (check refuses grains of radius {radius:g} m: pass check_cell a radius the cell fits)")
    floor = stroke  # insert_grains' floor (the top of the stroke; a lid moving with the base is above it there)
    result = _value("insertion", lambda: cell.insertion_height(floor, stroke))
    _require("insertion", isinstance(result, tuple) and len(result) == 2 and _is_number(result[0])
             and result[1] in (True, False) and result[0] > floor + 2.0 * radius
             and (math.isfinite(result[0]) or not result[1]),
             lambda _: f"insertion_height({floor:g}, {stroke:g}) = {result!r}, not (top > floor + 2 radius, fill)")
    if result[1]:
        return floor + radius, result[0] - radius
    radii = np.full(_COLUMN_GRAINS, radius)
    height = _value("insertion", lambda: cell.column_height(radii, _PACKING))
    _require("insertion", _finite([height]) and height > 0.0,
             lambda _: f"column_height({_COLUMN_GRAINS} grains of {radius:g} m, {_PACKING}) = {height!r} m, expected "
                       "finite and > 0")
    return floor + radius, min(result[0] - radius, floor + radius + height)


def _check_lateral(cell, walls, radius, stroke, heights, rng):
    """The lateral check; returns the centres drawn (m, (M, 2))."""
    drawn = []
    for radius_max in (0.5 * radius, radius):
        result = _value("lateral", lambda: cell.lateral(radius_max))
        _require("lateral", isinstance(result, tuple) and len(result) == 2 and _finite(result[:1]) and result[0] > 0
                 and callable(result[1]), lambda _: f"lateral({radius_max:g}) must be (area > 0, draw), got {result!r}")
        for r in (radius_max, 0.5 * radius_max):
            centres = [_value("lateral", lambda: tuple(result[1](r, rng))) for _ in range(_DRAWS)]
            _require("lateral", [len(c) == 2 and _finite(c) for c in centres],
                     lambda k: f"draw({r:g}, rng) must give a centre (x, y) of two finite numbers, got {centres[k]!r}")
            z = heights[0] - radius + r + (heights[1] - heights[0]) * rng.random(_DRAWS)
            grains = _Grains(np.column_stack([centres, z]), np.zeros((_DRAWS, 3)), np.full(_DRAWS, r),
                             np.full(_DRAWS, stroke), np.zeros(_DRAWS))  # walls that move where the floor is
            for wall in walls:
                placed = grains if wall.moves_with_base else attrs.evolve(grains, shift=0.0 * grains.shift)
                overlap = _on_wall(wall, _overlap, wall.primitive, placed, wall.parameters, "lateral")
                _require("lateral", ~(overlap > 1e-9 * r),
                         lambda k: f"lateral({radius_max:g}) drew {placed.describe(k)}, at a height the insertion "
                                   f"uses, which overlaps {wall.name} by {overlap[k]:.6g} m: drawn grains must lie "
                                   f"inside the cell")
            drawn.append(np.array(centres, dtype=float))
    return np.concatenate(drawn)


def _check_periods(cell, walls, grains, drawn, radius):
    periods, origin = (_value("periods", lambda name=name: tuple(getattr(cell, name))) for name in ("periods", "origin"))
    _require("periods", len(periods) == 3 and _finite(periods, 0.0) and len(origin) == 3 and _finite(origin),
             lambda _: f"periods must be three finite numbers >= 0, origin three finite numbers: {periods}, {origin}")
    for k, period in enumerate(periods):
        if period > 0.0 and k < 2:
            _require("periods", (drawn[:, k] >= origin[k]) & (drawn[:, k] <= origin[k] + period),
                     lambda m: f"lateral drew the centre {_vector(drawn[m])}, outside the periodic box "
                               f"[{origin[k]:g}, {origin[k] + period:g}] m along {'xyz'[k]}")
        for wall in walls if period > 0.0 else ():
            here = _overlap(wall.primitive, grains, wall.parameters, "periods")
            there = _overlap(wall.primitive, grains, wall.parameters, "periods", x=grains.x + period * np.eye(3)[k])
            _require("periods", (np.abs(there - here) <= 1e-9 * radius) | (np.isnan(there) & np.isnan(here)),
                     lambda m: f"{wall.name} is not periodic along {'xyz'[k]}: {grains.describe(m)} overlaps it by "
                               f"{here[m]:.6g} m, one period ({period:g} m) further by {there[m]:.6g} m (no wall may "
                               f"depend on a periodic coordinate: the kernels keep positions unwrapped)")


def _check_to_dict(cell, registry):
    import yaml

    from granflow.cells import Cylinder
    from granflow.config.fields import build_component

    data = _value("to_dict", cell.to_dict)
    plain = _value("to_dict", lambda: yaml.safe_load(yaml.safe_dump(data)))
    _require("to_dict", isinstance(data, dict) and plain == data,
             lambda _: f"to_dict() must give a mapping of plain YAML data, got {data!r}")
    _require("to_dict", data.get("type", Cylinder.name) == type(cell).name and ("type" in data or type(cell) is Cylinder),
             lambda _: f"to_dict() must give type: {type(cell).name!r} (only the default cylinder may leave it out), "
                       f"got {data.get('type')!r}")
    rebuilt = _value("to_dict", lambda: build_component("cell", {"type": Cylinder.name, **plain}, "cell", registry),
                     f" (build_component('cell', {plain!r}); a plugin's cell must be registered: install it, or pass "
                     f"registry=build_registry(extra_plugins=(plugin,)))")
    _require("to_dict", type(rebuilt) is type(cell) and rebuilt == cell,
             lambda _: f"build_component('cell', to_dict()) gives {rebuilt!r}, not {cell!r}")
