"""``granflow impact``: integrate one binary impact and print restitution, contact time and
maximum overlap; for an oblique impact, or one with tangential/rolling sub-models, also the
outgoing tangential velocity, spin and tangential restitution.

The oblique and frictional impact is ``granflow.contact.oblique_impact.oblique_impact``.
"""
import contextlib

from granflow.contact.impact import impact, pair_effective_radius
from granflow.contact.oblique_impact import oblique_impact
from granflow.errors import ConfigError, InputError

OPTIONS = {"velocity": "--velocity", "effective_mass": "--effective-mass", "effective_radius": "--effective-radius",
           "dt": "--dt",
           "tangential_velocity": "--tangential-velocity", "angular_velocity": "--angular-velocity",
           "radius": "--radius", "inertia_factor": "--inertia-factor", "pair": "--pair", "backend": "--backend",
           "tangential": "--tangential", "rolling": "--rolling"}
"""The options of ``granflow.impact``'s arguments; a law parameter NAME is ``--param NAME``, a
sub-model parameter NAME ``--tangential NAME`` (``--rolling NAME``)."""
SUBMODEL_OPTIONS = ("tangential", "rolling")


def add_arguments(parser):
    parser.add_argument("--law", required=True, help="contact law name (see `granflow plugins`)")
    parser.add_argument("--velocity", type=float, required=True, help="impact speed, m/s")
    parser.add_argument("--effective-mass", type=float, required=True, help="effective mass, kg")
    parser.add_argument("--effective-radius", type=float,
                        help="effective radius R_eff, m (r on a wall, r1 r2/(r1 + r2) between two grains): required by a "
                             "law written per unit size, e.g. hertz_material; default with --radius: the pair's")
    parser.add_argument("--integrator", default="velocity_verlet")
    parser.add_argument("--dt", type=float, help="time step, s (default: contact time / 100; 1/5 to 1e-6 of it, and "
                        "no longer than the damping time)")
    parser.add_argument("--restitution", type=float,
                        help="calibrate the damping to this restitution first (then give no --param damping)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a law parameter, e.g. --param stiffness=1.47e7 (repeatable)")
    parser.add_argument("--tangential-velocity", type=float, default=0.0,
                        help="incoming tangential velocity, m/s (two grains: relative; default 0)")
    parser.add_argument("--angular-velocity", type=float, default=0.0,
                        help="incoming spin, rad/s, signed so that ω r = v_t rolls on the base (two grains: each "
                             "grain's; default 0)")
    parser.add_argument("--tangential", metavar="TYPE:NAME=VALUE,...",
                        help="tangential sub-model, e.g. linear_history:stiffness=2.9e3,damping=0,friction=0.3 (the "
                             "impact then runs on the engine)")
    parser.add_argument("--rolling", metavar="TYPE:NAME=VALUE,...",
                        help="rolling sub-model, e.g. sds:stiffness=1e3,damping=0,friction=0.1")
    parser.add_argument("--radius", type=float, help="grain radius, m (required with a sub-model or a spin)")
    parser.add_argument("--inertia-factor", type=float, default=0.4, help="I = f m r² (default 0.4, a solid sphere)")
    parser.add_argument("--pair", choices=("grain_base", "grain_grain"), default="grain_base",
                        help="a grain on the static base (m = effective mass) or two equal grains (m = 2 x effective "
                             "mass); default grain_base")
    parser.add_argument("--backend", choices=("auto", "numba", "numpy"), default="auto",
                        help="engine backend of an impact with sub-models (as run.backend; numba compiles its kernel "
                             "on first use)")


def main(args):
    from granflow.registry import get_registry

    parameters = {}
    for item in args.param:
        name, sep, value = (part.strip() for part in item.partition("="))
        if not sep or not name:
            raise InputError(f"--param {item!r}: expected NAME=VALUE")
        try:
            parameters[name] = float(value)
        except ValueError:
            raise InputError(f"--param {name}: must be a number, got {value!r}") from None
    submodels = {option: _submodel_spec(option, getattr(args, option)) for option in SUBMODEL_OPTIONS}
    try:
        law_cls = get_registry().get("contact_law", args.law)
    except InputError as exc:
        raise InputError(f"--law: {exc}") from None
    try:
        get_registry().get("integrator", args.integrator)
    except InputError as exc:
        raise InputError(f"--integrator: {exc}") from None
    with _options_named():
        law = _law(law_cls, parameters) if args.restitution is None else _calibrated_law(args, law_cls, parameters)
        result = _impact(law, args, submodels)
    print(f"restitution  = {result.restitution:.8f}")
    print(f"contact_time = {result.contact_time:.6e} s")
    print(f"max_overlap  = {result.max_overlap:.6e} m")
    if _oblique(args, submodels):
        print(f"tangential_velocity    = {result.tangential_velocity:.8g} m/s")
        print(f"angular_velocity       = {result.angular_velocity:.8g} rad/s")
        print(f"tangential_restitution = {result.tangential_restitution:.8f}")
    print(f"dt = {result.dt:.4e} s, steps = {result.steps}")
    return 0


def _oblique(args, submodels):
    return args.tangential_velocity != 0.0 or args.angular_velocity != 0.0 or any(submodels.values())


def _impact(law, args, submodels):
    if not _oblique(args, submodels):  # the head-on impact, as granflow.impact computes it
        return impact(law, args.velocity, args.effective_mass, integrator=args.integrator, dt=args.dt,
                      effective_radius=_effective_radius(args))
    return oblique_impact(law, args.velocity, args.effective_mass, integrator=args.integrator, dt=args.dt,
                  tangential_velocity=args.tangential_velocity, angular_velocity=args.angular_velocity,
                  radius=args.radius, inertia_factor=args.inertia_factor, pair=args.pair, backend=args.backend,
                  effective_radius=args.effective_radius, **submodels)


def _submodel_spec(option, text):
    """``{type: TYPE, NAME: VALUE, ...}`` of ``--tangential``/``--rolling`` TYPE[:NAME=VALUE,...]
    (None if not given); an InputError naming the option otherwise."""
    if text is None:
        return None
    kind, _, rest = (part.strip() for part in text.partition(":"))
    if not kind:
        raise InputError(f"--{option} {text!r}: expected TYPE:NAME=VALUE,... (e.g. linear_history:stiffness=2.9e3,"
                         f"damping=0,friction=0.3)")
    spec = {"type": kind}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        name, sep, value = (part.strip() for part in item.partition("="))
        if not sep or not name:
            raise InputError(f"--{option} {item!r}: expected NAME=VALUE")
        if name == "type" or name in spec:
            raise InputError(f"--{option} {name}: given twice")
        try:
            spec[name] = float(value)
        except ValueError:
            raise InputError(f"--{option} {name}: must be a number, got {value!r}") from None
    return spec


def _law(law_cls, parameters):
    from granflow.config.fields import structure

    return structure(law_cls, parameters, "")


def _calibrated_law(args, law_cls, parameters):
    """The law with its damping calibrated to ``--restitution`` (a damping given too is refused)."""
    import granflow

    damping_name = law_cls.damping_parameter
    if damping_name is None:
        raise InputError(f"--restitution: contact law {args.law!r} has no damping to calibrate")
    if damping_name in parameters:
        raise InputError(f"--restitution: give either --restitution or --param {damping_name}, not both")
    law = _law(law_cls, {**parameters, damping_name: 0.0})
    try:
        damping = granflow.calibrate(law, args.restitution, args.velocity, args.effective_mass,
                                     integrator=args.integrator, effective_radius=_effective_radius(args))
    except ConfigError as exc:
        raise ConfigError("--restitution" if exc.path == "restitution" else exc.path, exc.message) from None
    print(f"calibrated {damping_name} = {damping:.8g}")
    return law.with_parameters(**{damping_name: damping})


def _effective_radius(args):
    """R_eff (m) of the impact: ``--effective-radius``, else the pair's from ``--radius`` (or None)."""
    if args.effective_radius is not None:
        return args.effective_radius
    return pair_effective_radius(args.radius, args.pair)


@contextlib.contextmanager
def _options_named():
    """A ConfigError about an argument of ``granflow.impact`` or a law parameter, re-raised
    naming its command-line option (``--dt``, ``--param stiffness``)."""
    try:
        yield
    except ConfigError as exc:
        if exc.path.startswith("--"):
            raise
        raise ConfigError(_option_of(exc.path), exc.message) from None


def _option_of(path):
    """The command-line option of an error's key path: ``dt`` -> ``--dt``, ``tangential.friction``
    -> ``--tangential friction``, ``tangential.type`` -> ``--tangential``, a law parameter NAME
    -> ``--param NAME``."""
    head, _, name = path.partition(".")
    if head in SUBMODEL_OPTIONS:
        return f"--{head} {name}" if name and name != "type" else f"--{head}"
    return OPTIONS.get(path, f"--param {path}" if path else "--param")
