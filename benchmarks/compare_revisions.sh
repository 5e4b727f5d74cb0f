#!/usr/bin/env bash
# µs per step of this checkout against another revision of granflow, in alternating runs of
# `granflow bench` in the same session (machines differ by up to 1.5x between sessions: only the
# ratio measured here means anything).
# usage: benchmarks/compare_revisions.sh REVISION [granflow bench options...]
#        e.g. benchmarks/compare_revisions.sh 2a3d08a --sizes 40,1000 --backends numba
#        REPS=3 alternating repetitions; each prints both tables, then the per-size medians and
#        their ratio (this checkout / REVISION).
set -euo pipefail
[[ $# -ge 1 ]] || { echo "compare_revisions.sh: give a revision (e.g. HEAD~1)" >&2; exit 2; }
revision=$1; shift
REPS=${REPS:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
git -C "$here" rev-parse --verify --quiet "$revision^{commit}" >/dev/null \
  || { echo "compare_revisions.sh: unknown revision '$revision'" >&2; exit 2; }
other=$(mktemp -d); tmp=$(mktemp -d)
trap 'git -C "$here" worktree remove --force "$other" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git -C "$here" worktree add --detach "$other" "$revision" >/dev/null 2>&1
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
for ((i = 1; i <= REPS; i++)); do
  for tree in "$other" "$here"; do
    name=$([[ $tree == "$here" ]] && echo this || echo "$revision")
    (cd "$tree" && PYTHONPATH="$tree" python3 -m granflow.cli bench "$@") \
      | awk -v name="$name" '/us\/step/ {for (k = 1; k <= NF; k++) if ($k == "us/step") c = k; next}
                             /^[a-z]+ +[0-9]/ {print name, $2, $c}' | tee -a "$tmp/times"
  done
done
echo "grains  median us/step ($revision)  median us/step (this)  this/$revision"
awk '{print $2}' "$tmp/times" | sort -un | while read -r grains; do
  old=$(awk -v g="$grains" -v n="$revision" '$1 == n && $2 == g {print $3}' "$tmp/times" | median)
  new=$(awk -v g="$grains" '$1 == "this" && $2 == g {print $3}' "$tmp/times" | median)
  awk -v g="$grains" -v a="$old" -v b="$new" 'BEGIN {printf "%6d  %22.3f  %21.3f  %8.3f\n", g, a, b, b / a}'
done
