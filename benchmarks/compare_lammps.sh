#!/usr/bin/env bash
# Whole-process wall time of a 2-second (simulated) run of the 100 Hz, 40-grain bed: granflow
# against LAMMPS (benchmarks/lammps), same dt (4.22e-7 s), sparse output, one core each.
# usage: benchmarks/compare_lammps.sh [path/to/lmp]   (LAMMPS: python -m venv /tmp/lmpenv &&
#        /tmp/lmpenv/bin/pip install 'lammps[mpi]'); REPS=3 alternating repetitions; every time, the
#        medians and the best (noise on a shared VM only adds time) and their ratios are printed.
#        FRICTION=1: the frictional bed instead, configs/sheikh2015_friction.yaml against
#        lammps/bed.in -var friction 1 (tangential linear_history on every contact, limit_damping).
set -euo pipefail
LMP=${1:-/tmp/lmpenv/bin/lmp}
REPS=${REPS:-3}
FRICTION=${FRICTION:-0}
here=$(cd "$(dirname "$0")" && pwd)
configs=$(cd "$here/../configs" && pwd)
case "$FRICTION" in
  0) config="$configs/sheikh2015.yaml"; lammps_vars=(-var friction 0) ;;
  1) config="$configs/sheikh2015_friction.yaml"; lammps_vars=(-var friction 1) ;;
  *) echo "compare_lammps.sh: FRICTION must be 0 or 1, got '$FRICTION'" >&2; exit 2 ;;
esac
[[ -f "$config" ]] || { echo "compare_lammps.sh: $config not found" >&2; exit 2; }
# granflow's console script beside the interpreter that has it, called by its path as LAMMPS' lmp is
# (a version manager's shim on PATH, such as pyenv's, adds 0.05-0.1 s of bash to every start)
granflow=$(python3 -c 'import os, sys; print(os.path.join(os.path.dirname(sys.executable), "granflow"))')
[[ -x "$granflow" ]] || granflow=$(command -v granflow) \
  || { echo "compare_lammps.sh: no granflow command (pip install -e . first)" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
# granflow's modules byte-compiled once, as an installed package has them (a shell that sets
# PYTHONDONTWRITEBYTECODE would make every run compile about 100 modules again: 0.1-0.2 s)
unset PYTHONDONTWRITEBYTECODE
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N); awk -v a="$t0" -v b="$t1" 'BEGIN {print b-a}'; }

"$granflow" run "$config" -o "$tmp/warm.nc" --set run.duration=0.001 --set run.settle=0 \
  --set run.dt=4.22e-7 --set 'diagnostics=[]' >/dev/null  # compile (or load) the kernel once, untimed
g=(); l=()
for ((i = 1; i <= REPS; i++)); do
  g+=("$(seconds "$granflow" run "$config" -o "$tmp/g.nc" --set run.duration=2 \
        --set run.settle=0 --set run.dt=4.22e-7 --set 'diagnostics=[]' --set output.interval=0.1)")
  l+=("$(cd "$here/lammps" && seconds "$LMP" -in bed.in -log none -screen none -var N 40 -var R 0.009 \
        -var warm 0 -var steps 4739337 -var thermo 500000 "${lammps_vars[@]}")")
done
gm=$(printf '%s\n' "${g[@]}" | median); lm=$(printf '%s\n' "${l[@]}" | median)
gb=$(printf '%s\n' "${g[@]}" | sort -g | head -1); lb=$(printf '%s\n' "${l[@]}" | sort -g | head -1)
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {print a/b}'; }
echo "bed: $(basename "$config") against bed.in ${lammps_vars[*]}"
echo "granflow command: $granflow"
echo "granflow runs (s): ${g[*]}"
echo "LAMMPS runs (s):   ${l[*]}"
printf 'median: granflow %.2f s   LAMMPS %.2f s   LAMMPS/granflow %.2f\n' "$gm" "$lm" "$(ratio "$lm" "$gm")"
printf 'best:   granflow %.2f s   LAMMPS %.2f s   LAMMPS/granflow %.2f\n' "$gb" "$lb" "$(ratio "$lb" "$gb")"
