#!/usr/bin/env bash
# Submits a split `vwc tune` search to Slurm (issue 15): an array job of K parts of the budget
# (scripts/slurm/tune.sbatch) and a merge job (scripts/slurm/merge-tune.sbatch) that runs once
# every part has succeeded (--dependency=afterok) and writes DIR/tuned.yaml, the same file as
# the single-machine `vwc tune ARGS --budget B`. Prints the two job ids on stdout
# ("ARRAY MERGE"), what it did on stderr.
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
name=submit-tune
source "$here/submit_common.sh"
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
    *) Fail "unknown option '$1' (see the usage at the top of $0)" ;;
  esac
done
CheckRunFolder
if [[ -n $rerun ]]; then
  [[ -f $run_dir/tune.args && -f $run_dir/task_count ]] ||
    Fail "$run_dir: no earlier submission to rerun"
  array=$rerun
else
  [[ $budget =~ ^[1-9][0-9]*$ ]] || Fail "--budget: expected B >= 1"
  [[ $tasks =~ ^[1-9][0-9]*$ ]] && ((tasks <= budget)) || Fail "--tasks: expected 1 <= K <= B"
  RefuseOptions "--budget --trials --out --jobs" "set by the script or the tasks" "$@"
  printf '%s\0' "$@" --budget "$budget" >"$run_dir/tune.args"
  echo "$budget" >"$run_dir/budget"
  echo "$tasks" >"$run_dir/task_count"
  array=0-$((tasks - 1))
fi
SubmitWithMerge "$array" "$here/tune.sbatch" "$here/merge-tune.sbatch" "$run_dir/tuned.yaml"
