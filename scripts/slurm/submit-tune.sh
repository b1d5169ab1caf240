#!/usr/bin/env bash
# Submits a split `vwc tune` search to Slurm (issue 15): an array job of K parts of the budget
# (scripts/slurm/tune.sbatch) and a merge job (scripts/slurm/merge-tune.sbatch) that runs once
# every part has succeeded (--dependency=afterok) and writes DIR/tuned.yaml, the same file as
# the single-machine `vwc tune ARGS --budget B`. Prints the two job ids on stdout ("ARRAY MERGE"), what it did on stderr.
#
# Usage: scripts/slurm/submit-tune.sh --tasks K --budget B --run-dir DIR [--vwc PATH]
#            [-- TUNE_ARGS...]
#        scripts/slurm/submit-tune.sh --rerun LIST --run-dir DIR [--vwc PATH]
#   TUNE_ARGS   `vwc tune` arguments (--scenes, --train-seeds, --test-seeds, --search-seed,
#               --frames, --params), not --budget (given above), --trials, --out or --jobs
#   --rerun 1,3 the parts 1 and 3 again, with the run folder's arguments, and the merge again
# sbatch's own environment variables reach both jobs (SBATCH_PARTITION, SBATCH_ACCOUNT, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
vwc="$here/../../build/vwc"
tasks="" budget="" run_dir="" rerun=""
while (($#)); do
  case "$1" in
    --tasks) tasks=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --vwc) vwc=$2; shift 2 ;;
    --rerun) rerun=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "submit-tune: unknown option '$1' (see the usage at the top of $0)" >&2; exit 1 ;;
  esac
done
[[ -n $run_dir ]] || { echo "submit-tune: --run-dir is required" >&2; exit 1; }
[[ -x $vwc ]] || { echo "submit-tune: $vwc: no vwc binary (build it, or give --vwc)" >&2; exit 1; }
mkdir -p "$run_dir/logs"
run_dir=$(cd "$run_dir" && pwd) vwc=$(cd "$(dirname "$vwc")" && pwd)/$(basename "$vwc")
if [[ -n $rerun ]]; then
  [[ -f $run_dir/tune.args && -f $run_dir/task_count ]] ||
    { echo "submit-tune: $run_dir: no earlier submission to rerun" >&2; exit 1; }
  array=$rerun
else
  [[ $budget =~ ^[1-9][0-9]*$ ]] || { echo "submit-tune: --budget: expected B >= 1" >&2; exit 1; }
  [[ $tasks =~ ^[1-9][0-9]*$ ]] && ((tasks <= budget)) ||
    { echo "submit-tune: --tasks: expected 1 <= K <= the budget" >&2; exit 1; }
  for a in "$@"; do
    case "$a" in
      --budget | --budget=* | --trials | --trials=* | --out | --out=* | --jobs | --jobs=*)
        echo "submit-tune: $a: set by the script or the tasks, not an argument of the search" >&2
        exit 1 ;;
    esac
  done
  printf '%s\0' "$@" --budget "$budget" >"$run_dir/tune.args"
  echo "$budget" >"$run_dir/budget"
  echo "$tasks" >"$run_dir/task_count"
  array=0-$((tasks - 1))
fi
export VWC=$vwc VWC_RUN_DIR=$run_dir
array_job=$(sbatch --parsable --array="$array" --output="$run_dir/logs/tune-%A_%a.out" \
  "$here/tune.sbatch")
array_job=${array_job%%;*}  # "id;cluster" on a federation
merge_job=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$run_dir/logs/merge-%j.out" "$here/merge-tune.sbatch")
echo "submit-tune: parts: job $array_job (array $array), merge: job ${merge_job%%;*} -> $run_dir/tuned.yaml" >&2
echo "$array_job ${merge_job%%;*}"
