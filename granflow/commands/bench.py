"""Time the step loop: µs per step for the paper's bed, and for wider beds."""


def add_arguments(parser):
    parser.add_argument("--config", default="configs/sheikh2015.yaml", help="bed config (default: %(default)s)")
    parser.add_argument("--sizes", default="40,1000,10000", help="comma-separated grain counts")
    parser.add_argument("--repeats", type=int, default=5, help="timed blocks per size (the median is shown)")
    parser.add_argument("--backends", default="numpy,numba", help="comma-separated backends")


def main(args):
    from granflow.benchmark import bench_table, format_table
    from granflow.errors import InputError

    try:
        sizes = tuple(int(size) for size in args.sizes.split(","))
    except ValueError:
        raise InputError(f"--sizes: expected comma-separated integers, got {args.sizes!r}") from None
    for backend in args.backends.split(","):
        print(format_table(bench_table(args.config, sizes, args.repeats, backend=backend), backend), flush=True)
    return 0
