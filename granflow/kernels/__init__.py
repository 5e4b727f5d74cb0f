"""Step kernels: the numpy reference stepper and the compiled (numba) one."""
import warnings

from granflow.errors import ConfigError


def make_stepper(simulation):
    """(backend name, stepper) for ``run.backend``: ``numpy``; ``numba``; ``auto`` (numba when
    installed); ``lammps`` (``granflow.lammps``). A contact law or sub-model numba cannot compile draws one warning naming the
    run's laws and sub-models, and the run falls back to numpy."""
    from granflow.kernels.numpy_stepper import NumpyStepper

    wanted, threads = simulation.config.run.backend, simulation.config.run.threads
    if wanted == "lammps":
        from granflow.lammps.stepper import LammpsStepper

        return "lammps", LammpsStepper(simulation)
    from granflow.kernels.numba_backend import numba_available

    if wanted == "numpy" or not numba_available():
        if wanted == "numba":
            raise ConfigError("run.backend", "numba is not installed (pip install numba), use numpy")
        if threads != "auto" and threads > 1:
            raise ConfigError("run.threads", f"{threads} threads need the numba backend (the numpy reference runs on "
                                             "one)" + ("" if wanted == "numpy" else ": numba is not installed"))
        return "numpy", NumpyStepper(simulation)
    if simulation.integrator.kernel is None:
        warnings.warn(f"integrator {simulation.integrator.name!r} has no compiled kernel; running on numpy")
        return "numpy", NumpyStepper(simulation)
    return _compiled_stepper(simulation)


def _compiled_stepper(simulation):
    """The compiled stepper: on one thread, the ahead-of-time module when one was built for
    these laws (no numba import), else numba's JIT kernel, from which the ahead-of-time module
    is then built (unless ``$GRANFLOW_AHEAD_OF_TIME`` is 0); on several (``run.threads``), the
    threaded JIT kernel. Processes that want the same JIT kernel at once (a sweep's workers, a
    test suite on every core) compile it once: the others wait on its lock file, then load it
    from numba's cache."""
    from granflow.cache import cache_dir, exclusive
    from granflow.kernels import ahead_of_time
    from granflow.kernels.numba_backend import NumbaStepper, kernel_source, kernel_variants, load_kernels
    from granflow.kernels.threads import resolve_threads

    threads = resolve_threads(simulation.config.run.threads, simulation.state.count)
    law_classes, frictions, cell = kernel_variants(simulation.config)
    source, digest = kernel_source(law_classes, frictions, cell, parallel=threads > 1)
    key = simulation.integrator.kernel
    compiled = ahead_of_time.load(digest, key) if threads == 1 else None
    if compiled is not None:
        stepper = NumbaStepper(simulation, compiled, threads)
        try:
            stepper.warm_up()
            return "numba", stepper
        except TypeError:  # argument types the module was not built for: use the JIT kernel
            pass
    from numba.core.errors import NumbaError

    try:
        with exclusive(cache_dir("kernels") / f"granflow_kernel_{digest}.{key}.lock"):  # one process compiles it,
            kernels = load_kernels(source, digest)  # others that want it wait, then load numba's cached copy
            stepper = NumbaStepper(simulation, kernels, threads)
            stepper.warm_up()
    except NumbaError as exc:
        models = {model.name for variants in frictions for friction in variants
                  for model in (friction.tangential, friction.rolling) if model is not None}
        names = ", ".join(sorted({cls.name for classes in law_classes for cls in classes}))
        also = f" or sub-model(s) {', '.join(sorted(models))}" if models else ""
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        warnings.warn(f"contact law(s) {names}{also} could not be compiled by numba ({first_line}); "
                      f"running on the numpy backend")
        from granflow.kernels.numpy_stepper import NumpyStepper

        return "numpy", NumpyStepper(simulation)
    if compiled is None and threads == 1 and ahead_of_time.builds_enabled():
        ahead_of_time.build_once(kernels, digest, key)
    return "numba", stepper
