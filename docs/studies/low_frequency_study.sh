#!/usr/bin/env bash
# The low-frequency study (issue 18, docs/studies/low_frequency.md), whole, in one command:
#   bash docs/studies/low_frequency_study.sh [--workers N | --scheduler tcp://HOST:8786] [HYPOTHESIS ...]
# from the repository root. Runs each hypothesis's sweep (configs/studies/low_frequency/<h>.yaml)
# into studies/low_frequency/<h>/ and draws its figure into docs/studies/figures/low_frequency/,
# printing the figure's numbers (Markdown tables) into <h>.md beside it. Resumable: a finished
# point is skipped, an interrupted one reruns whole; run it again after an interruption, or in
# the background (nohup bash docs/studies/low_frequency_study.sh > study.log 2>&1 &). With no
# HYPOTHESIS, all seven (h1_estimators ... h7_peak_velocity); the figures of a hypothesis are
# drawn as soon as its sweep is complete. With --scheduler, studies/ must be shared with the
# Dask workers.
set -euo pipefail
cd "$(dirname "$0")/../.."
executor=(--workers 2)
hypotheses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --workers|--scheduler)
      [ $# -ge 2 ] || { echo "low_frequency_study.sh: $1 needs a value" >&2; exit 2; }
      executor=("$1" "$2"); shift 2 ;;
    -*) echo "low_frequency_study.sh: unknown option $1 (known: --workers N, --scheduler ADDRESS)" >&2; exit 2 ;;
    *) hypotheses+=("$1"); shift ;;
  esac
done
[ ${#hypotheses[@]} -gt 0 ] || hypotheses=(h1_estimators h2_friction h3_fill h4_closed_cell h5_protocol
                                           h6_restitution h7_peak_velocity)
figures=docs/studies/figures/low_frequency
mkdir -p "$figures"
estimators=(--estimator gross_heat_flux --estimator net_heat_flux)
for h in "${hypotheses[@]}"; do
  config=configs/studies/low_frequency/$h.yaml
  [ -f "$config" ] || { echo "low_frequency_study.sh: no such hypothesis $h ($config)" >&2; exit 2; }
  granflow sweep "$config" -o "studies/low_frequency/$h" "${executor[@]}"
  summary=studies/low_frequency/$h/summary.nc
  case "$h" in
    h1_estimators)
      granflow plot low-frequency "$summary" -o "$figures/$h.png" "${estimators[@]}" \
        --estimator collision_heat_flux --estimator collision_heat_flux_first_episode \
        --estimator collision_heat_flux_without_gravity > "$figures/$h.md" ;;
    h4_closed_cell)
      granflow plot low-frequency "$summary" -o "$figures/$h.png" "${estimators[@]}" \
        --estimator boundary_net_heat_flux > "$figures/$h.md" ;;
    h5_protocol)
      granflow plot protocol "$summary" -o "$figures/$h.png" > "$figures/$h.md"
      granflow plot protocol "$summary" -o "${figures}/${h}_net.png" --estimator net_heat_flux > "$figures/${h}_net.md" ;;
    *)
      granflow plot low-frequency "$summary" -o "$figures/$h.png" "${estimators[@]}" > "$figures/$h.md" ;;
  esac
  echo "$h: figure $figures/$h.png, numbers $figures/$h.md"
done
