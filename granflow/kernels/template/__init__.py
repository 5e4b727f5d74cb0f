"""Source fragments of the compiled step kernel (numba); not imported as modules.

``granflow.kernels.numba_backend`` joins a generated header (the run's contact laws and the
shared geometry of ``granflow.kernels.contact_geometry``, compiled by numba) and these files, in
the order of ``FRAGMENTS``, into one generated module per combination of laws:

- ``pair_search.py``: the cell-list build of the Verlet pair list and its rebuild test;
- ``friction.py``: friction at the side wall and the base, the dissipation split and the release
  of the histories of contacts that ended (compiled out of kernels without sub-models);
- ``contact_forces.py``: one force evaluation (pairs, side wall, base, gravity, torques) with the
  grain–base episode log and the per-replica accumulators;
- ``pair_rows.py``: the threaded kernel's pairs: evaluated at once into per-pair rows, then
  summed per replica and, into the accelerations, per grain in pair order; and the free-fall and
  per-grain accelerations both kernels take;
- ``stepping.py``: the entry points: the fused step loops ``run_verlet`` (which also makes the
  integrators' start evaluation: ``records.EVALUATION``) and ``run_gear``.

The same fragments make the single-thread kernel and the threaded one (the header's
``PARALLEL``; ``granflow.kernels.threads``), which differ where a loop runs on numba's threads:
the threaded kernel's pairs go through ``pair_rows.py``, and its step makes one pass over the
grains (``step_grains``) where the single-thread kernel makes several flat loops.
"""
FRAGMENTS = ("pair_search.py", "friction.py", "contact_forces.py", "pair_rows.py", "stepping.py")
