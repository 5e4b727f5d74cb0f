"""``run.backend: lammps``: granflow's run on LAMMPS' GRANULAR package, through its Python module.

``translate`` turns the config into LAMMPS commands (and refuses, on one line, what LAMMPS cannot
run as granflow means it), ``stepper`` advances a Simulation on them (granflow's bed, run loop,
output and diagnostics; LAMMPS' step), ``library`` loads LAMMPS and its MPI. On several MPI
ranks, ``mpirun -n K granflow run CONFIG --set run.backend=lammps`` splits the bed over them.
"""
