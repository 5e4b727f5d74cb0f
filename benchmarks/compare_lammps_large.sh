#!/usr/bin/env bash
# Large beds, granflow against LAMMPS on the same bed (issue 17): particle-steps per second of
# granflow's compiled kernel on 1 and on all threads, and of LAMMPS (run.backend: lammps, the same
# config translated) on 1 and on all MPI ranks, each in a process of its own (as a user's run is:
# a threaded kernel timed in one process with a single-thread one runs slower on this machine's
# virtual cores), each from the same inserted and briefly settled bed
# (`granflow bench`: the config's bed widened to N grains at the paper's loading, settled for
# 0.05 s or what ten 2-second budgets allow, then timed in blocks of fixed steps; LAMMPS' time is
# that inside its runs), REPS alternating repetitions, medians; and the peak memory of each process
# (its resident set, MB, and per grain). Around each process, `python -m granflow.core_scaling`
# times a compute-bound loop on WORKERS threads against one: the "cores" column is the lowest of
# a row's (at best WORKERS; well below it, this virtual machine's cores were shared with other work,
# and the timings on several threads or ranks measure that). A process whose lower figure is under
# MIN_CORES (default 0.7 WORKERS) is timed again after a pause, up to RETRIES times (default 3),
# granflow's and LAMMPS' alike; the last timing is kept.
# usage: benchmarks/compare_lammps_large.sh [SIZES]      (default 1e4,1e5; e.g. 1e4,1e5,1e6)
#        REPS=3 repetitions; CONFIG=configs/sheikh2015_friction.yaml; WORKERS=$(nproc) threads and ranks;
#        MIN_CORES, RETRIES (above).
#        Needs the lammps extra (pip install -e ".[lammps]": lammps[mpi], mpi4py) and mpirun on PATH
#        or beside the Python interpreter.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
SIZES=${1:-1e4,1e5}
REPS=${REPS:-3}
CONFIG=${CONFIG:-$here/configs/sheikh2015_friction.yaml}
WORKERS=${WORKERS:-$(nproc)}
MIN_CORES=${MIN_CORES:-$(awk -v w="$WORKERS" 'BEGIN {print 0.7 * w}')}
RETRIES=${RETRIES:-3}
[[ "$RETRIES" =~ ^[1-9][0-9]*$ ]] || { echo "compare_lammps_large.sh: RETRIES must be a positive integer, got '$RETRIES'" >&2; exit 2; }
[[ "$MIN_CORES" =~ ^[0-9]+([.][0-9]*)?$ ]] || { echo "compare_lammps_large.sh: MIN_CORES must be a number, got '$MIN_CORES'" >&2; exit 2; }
python=$(command -v python3)
mpirun=$(dirname "$python")/mpirun
[[ -x "$mpirun" ]] || mpirun=$(command -v mpirun) || { echo "compare_lammps_large.sh: no mpirun" >&2; exit 2; }
[[ -f "$CONFIG" ]] || { echo "compare_lammps_large.sh: $CONFIG not found" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
# one `granflow bench` call; appends "code grains workers us/step particle-steps/s peak-MB cores" rows
bench() {
  local code=$1 attempt cores; shift
  for ((attempt = 1; attempt <= RETRIES; attempt++)); do
    cores=$("$python" -m granflow.core_scaling "$WORKERS")
    /usr/bin/time -f "%M" -o "$tmp/rss" "$@" --config "$CONFIG" --sizes "$size" --repeats 5 > "$tmp/out"
    cores=$(printf '%s\n%s\n' "$cores" "$("$python" -m granflow.core_scaling "$WORKERS")" | sort -g | head -1)
    awk -v c="$cores" -v m="$MIN_CORES" 'BEGIN {exit !(c >= m)}' && break
    if ((attempt < RETRIES)); then echo "($code, $size grains: cores $cores < $MIN_CORES, timed again)" >&2; sleep 20; fi
  done
  awk -v code="$code" -v rss="$(tail -1 "$tmp/rss")" -v cores="$cores" \
    '/^(numba|lammps) +[0-9]/ {print code, $2, $4, $5, $7, rss / 1024, cores}' "$tmp/out" | tee -a "$tmp/rows"
}
for ((i = 1; i <= REPS; i++)); do
  for size in ${SIZES//,/ }; do
    bench granflow "$python" -m granflow.cli bench --backends numba --threads 1
    bench granflow "$python" -m granflow.cli bench --backends numba --threads "$WORKERS"
    bench lammps "$python" -m granflow.cli bench --backends lammps
    bench lammps "$mpirun" -n "$WORKERS" "$python" -m granflow.cli bench --backends lammps
  done
done
echo
echo "code      grains workers  median us/step  median particle-steps/s  peak MB  kB/grain  cores"
sort -k1,1 -k2,2g -k3,3n "$tmp/rows" | awk '
  { key = $1 " " $2 " " $3; n[key]++; us[key, n[key]] = $4; ps[key, n[key]] = $5; mb[key] = ($6 > mb[key] ? $6 : mb[key])
    cores[key] = (n[key] == 1 || $7 < cores[key] ? $7 : cores[key])
    if (!(key in seen)) { seen[key] = 1; order[++keys] = key } }
  function median(a, key, count,    i, j, t, v) {
    for (i = 1; i <= count; i++) v[i] = a[key, i]
    for (i = 1; i <= count; i++) for (j = i + 1; j <= count; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return count % 2 ? v[(count + 1) / 2] : (v[count / 2] + v[count / 2 + 1]) / 2 }
  END { for (k = 1; k <= keys; k++) { key = order[k]; split(key, f, " ")
          printf "%-9s %7d %7d  %14.1f  %23.3e  %7.0f  %8.2f  %5.2f\n", f[1], f[2], f[3], median(us, key, n[key]),
                 median(ps, key, n[key]), mb[key], mb[key] * 1024 / f[2], cores[key] } }' | tee "$tmp/table"
echo
echo "granflow / LAMMPS, particle-steps per second at equal workers:"
awk '{ rate[$1 SUBSEP $2 SUBSEP $3] = $5; sizes[$2] = 1; workers[$3] = 1 }
     END { for (s in sizes) for (w in workers) {
             g = "granflow" SUBSEP s SUBSEP w; l = "lammps" SUBSEP s SUBSEP w
             if ((g in rate) && (l in rate)) printf "  %7d grains, %d worker(s): %.2f\n", s, w, rate[g] / rate[l] } }' \
  "$tmp/table" | sort -k1,1n -k3,3n
