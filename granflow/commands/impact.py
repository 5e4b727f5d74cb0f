"""Integrate one binary impact and print restitution, contact time and maximum overlap."""
from granflow.errors import InputError


def add_arguments(parser):
    parser.add_argument("--law", required=True, help="contact law name (see `granflow plugins`)")
    parser.add_argument("--velocity", type=float, required=True, help="impact speed, m/s")
    parser.add_argument("--effective-mass", type=float, required=True, help="effective mass, kg")
    parser.add_argument("--integrator", default="velocity_verlet")
    parser.add_argument("--dt", type=float, help="time step, s (default: contact time / 100)")
    parser.add_argument("--restitution", type=float, help="calibrate the damping to this restitution first")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="a law parameter, e.g. --param stiffness=1.47e7 (repeatable)")


def main(args):
    import granflow
    from granflow.config.fields import build_component, parse_number

    parameters = {}
    for item in args.param:
        name, sep, value = item.partition("=")
        if not sep:
            raise InputError(f"--param {item!r}: expected NAME=VALUE")
        try:
            parameters[name] = float(value)
        except ValueError:
            raise InputError(f"--param {name}: must be a number, got {value!r}") from None
    velocity = parse_number(args.velocity, "--velocity", minimum=0, exclusive_minimum=True)
    mass = parse_number(args.effective_mass, "--effective-mass", minimum=0, exclusive_minimum=True)
    law = build_component("contact_law", {"type": args.law, **parameters}, "--param") \
        if args.restitution is None else _calibrated_law(args, parameters, velocity, mass)
    result = granflow.impact(law, velocity, mass, integrator=args.integrator, dt=args.dt)
    print(f"restitution  = {result.restitution:.8f}")
    print(f"contact_time = {result.contact_time:.6e} s")
    print(f"max_overlap  = {result.max_overlap:.6e} m")
    print(f"dt = {result.dt:.4e} s, steps = {result.steps}")
    return 0


def _calibrated_law(args, parameters, velocity, mass):
    """The law with its damping calibrated to ``--restitution`` (any given damping is replaced)."""
    import granflow
    from granflow.config.fields import build_component, component_class

    damping_name = component_class("contact_law", {"type": args.law}, "--law").damping_parameter
    if damping_name is None:
        raise InputError(f"--restitution: contact law {args.law!r} has no damping to calibrate")
    law = build_component("contact_law", {"type": args.law, **parameters, damping_name: 0.0}, "--param")
    damping = granflow.calibrate(law, args.restitution, velocity, mass, integrator=args.integrator)
    print(f"calibrated {damping_name} = {damping:.8g}")
    return law.with_parameters(**{damping_name: damping})
