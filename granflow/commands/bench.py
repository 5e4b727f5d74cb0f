"""Time the step loop: µs per step for the paper's bed, and for wider beds."""

BACKENDS = ("numpy", "numba", "auto", "lammps")
"""The values of ``run.backend`` that ``--backends`` may list."""


def add_arguments(parser):
    parser.add_argument("--config", default="configs/sheikh2015.yaml", help="bed config (default: %(default)s)")
    parser.add_argument("--sizes", default="40,1000,10000", help="comma-separated grain counts (1e4 style allowed)")
    parser.add_argument("--repeats", type=int, default=5, help="timed blocks per size (the median is shown)")
    parser.add_argument("--backends", default="numpy,numba", help="comma-separated backends (numpy, numba, auto, "
                        "lammps: on the ranks of mpirun -n K, shown in the threads column)")
    parser.add_argument("--replicas", default="1", help="comma-separated replica counts (run.replicas)")
    parser.add_argument("--threads", default="1", help="comma-separated thread counts of the numba backend "
                        "(run.threads), each timed on the same bed in turn")
    parser.add_argument("--radius-ratio", type=float, default=None,
                        help="bidisperse beds: the config's grains and grains this many times larger, in equal volumes")


def main(args):
    from granflow.benchmark import bench_table, format_table
    from granflow.errors import InputError

    sizes, replica_counts = _integers("--sizes", args.sizes), _integers("--replicas", args.replicas)
    threads = _integers("--threads", args.threads)
    if args.repeats < 1:
        raise InputError(f"--repeats: must be at least 1, got {args.repeats}")
    if args.radius_ratio is not None and not args.radius_ratio >= 1.0:
        raise InputError(f"--radius-ratio: must be a number >= 1, got {args.radius_ratio!r}")
    backends = [backend.strip() for backend in args.backends.split(",")]
    for backend in backends:
        if backend not in BACKENDS:
            raise InputError(f"--backends: {backend!r} is not a backend (known: {', '.join(BACKENDS)})")
    if threads != (1,) and ({"numpy", "lammps"} & set(backends)):
        raise InputError("--threads: threads are the numba backend's; give --backends numba (LAMMPS runs on the "
                         "ranks of mpirun -n K)")
    report = True
    if "lammps" in backends:  # on several MPI ranks, the first reports
        from granflow.lammps.library import world_rank

        report = world_rank() == 0
    if args.radius_ratio is not None and report:
        print(f"bidisperse beds: grains and grains {args.radius_ratio:g} times larger, in equal volumes", flush=True)
    several = max(threads) if max(threads) > 1 else None  # the cores' own scaling, before and after
    if several:
        from granflow.core_scaling import describe
        from granflow.kernels.threads import resolve_threads

        resolve_threads(several, 0)  # more threads than numba can start: one line, before any timing
        print(describe(several, "before"), flush=True)
    for backend in backends:
        rows = [row for replicas in replica_counts
                for row in bench_table(args.config, sizes, args.repeats, backend=backend, replicas=replicas,
                                       radius_ratio=args.radius_ratio, threads=threads)]
        if report:
            print(format_table(rows, backend), flush=True)
    if several:
        print(describe(several, "after"), flush=True)
    return 0


def _integers(option, text):
    from granflow.errors import InputError

    try:
        numbers = [float(value) for value in text.split(",")]
    except ValueError:
        raise InputError(f"{option}: expected comma-separated integers, got {text!r}") from None
    if not all(number.is_integer() for number in numbers):
        raise InputError(f"{option}: expected comma-separated integers, got {text!r}")
    values = tuple(int(number) for number in numbers)
    if min(values) < 1:
        raise InputError(f"{option}: expected positive integers, got {text!r}")
    return values
