#!/usr/bin/env bash
# Submits a sharded `vwc eval` sweep to Slurm (issue 15): an array job of N shards
# (scripts/slurm/eval.sbatch) and a merge job (scripts/slurm/merge-eval.sbatch) that runs once
# every shard has succeeded (--dependency=afterok). Prints the two job ids on stdout
# ("ARRAY MERGE"), what it did on stderr.
#
# Usage: scripts/slurm/submit-eval.sh --shards N --run-dir DIR [--vwc PATH] [-- EVAL_ARGS...]
#        scripts/slurm/submit-eval.sh --rerun LIST --run-dir DIR [--vwc PATH]
#   EVAL_ARGS   `vwc eval` arguments (scenes, --frames, --seeds, --methods, ...), not --shard,
#               --report or --jobs: the tasks set those (--jobs from --cpus-per-task); nor
#               --baseline or --write-baseline: a baseline is of a whole sweep, not a shard
#   --rerun 2,5 the shards 2 and 5 again, with the run folder's arguments, and the merge again
#   DIR         shared by the nodes: DIR/shards/i, DIR/report (the merged report), DIR/logs
# sbatch's own environment variables reach both jobs (SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
name=submit-eval
source "$here/submit_common.sh"
vwc="$here/../../build/vwc"
shards="" run_dir="" rerun=""
while (($#)); do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --vwc) vwc=$2; shift 2 ;;
    --rerun) rerun=$2; shift 2 ;;
    --) shift; break ;;
    *) Fail "unknown option '$1' (see the usage at the top of $0)" ;;
  esac
done
CheckRunFolder
if [[ -n $rerun ]]; then
  # the run folder's arguments, as the first submission wrote them
  [[ -f $run_dir/eval.args && -f $run_dir/shard_count ]] ||
    Fail "$run_dir: no earlier submission to rerun"
  array=$rerun
else
  [[ $shards =~ ^[1-9][0-9]*$ ]] || Fail "--shards: expected N >= 1"
  RefuseOptions "--shard --report --jobs" "set by the tasks, not an argument of the sweep" "$@"
  RefuseOptions "--baseline --write-baseline" "a baseline is of a whole sweep, not a shard" "$@"
  : >"$run_dir/eval.args"  # no arguments: the whole library, as `vwc eval` alone
  (($# == 0)) || printf '%s\0' "$@" >"$run_dir/eval.args"
  echo "$shards" >"$run_dir/shard_count"
  array=0-$((shards - 1))
fi
SubmitWithMerge "$array" "$here/eval.sbatch" "$here/merge-eval.sbatch" "$run_dir/report"
