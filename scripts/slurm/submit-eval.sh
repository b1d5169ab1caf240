#!/usr/bin/env bash
# Submits a sharded `vwc eval` sweep to Slurm (issue 15): an array job of N shards
# (scripts/slurm/eval.sbatch) and a merge job (scripts/slurm/merge-eval.sbatch) that runs once
# every shard has succeeded (--dependency=afterok). Prints the two job ids on stdout ("ARRAY MERGE"), what it did on stderr.
#
# Usage: scripts/slurm/submit-eval.sh --shards N --run-dir DIR [--vwc PATH] [-- EVAL_ARGS...]
#        scripts/slurm/submit-eval.sh --rerun LIST --run-dir DIR [--vwc PATH]
#   EVAL_ARGS   `vwc eval` arguments (scenes, --frames, --seeds, --methods, ...), not --shard,
#               --report or --jobs: the tasks set those (--jobs from --cpus-per-task)
#   --rerun 2,5 the shards 2 and 5 again, with the run folder's arguments, and the merge again
#   DIR         shared by the nodes: DIR/shards/i, DIR/report (the merged report), DIR/logs
# sbatch's own environment variables reach both jobs (SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
vwc="$here/../../build/vwc"
shards="" run_dir="" rerun=""
while (($#)); do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --vwc) vwc=$2; shift 2 ;;
    --rerun) rerun=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "submit-eval: unknown option '$1' (see the usage at the top of $0)" >&2; exit 1 ;;
  esac
done
[[ -n $run_dir ]] || { echo "submit-eval: --run-dir is required" >&2; exit 1; }
[[ -x $vwc ]] || { echo "submit-eval: $vwc: no vwc binary (build it, or give --vwc)" >&2; exit 1; }
mkdir -p "$run_dir/logs"
run_dir=$(cd "$run_dir" && pwd) vwc=$(cd "$(dirname "$vwc")" && pwd)/$(basename "$vwc")
if [[ -n $rerun ]]; then
  # the run folder's arguments, as the first submission wrote them
  [[ -f $run_dir/eval.args && -f $run_dir/shard_count ]] ||
    { echo "submit-eval: $run_dir: no earlier submission to rerun" >&2; exit 1; }
  array=$rerun
else
  [[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "submit-eval: --shards: expected N >= 1" >&2; exit 1; }
  for a in "$@"; do
    case "$a" in
      --shard | --shard=* | --report | --report=* | --jobs | --jobs=*)
        echo "submit-eval: $a: set by the tasks, not an argument of the sweep" >&2; exit 1 ;;
    esac
  done
  printf '%s\0' "$@" >"$run_dir/eval.args"
  echo "$shards" >"$run_dir/shard_count"
  array=0-$((shards - 1))
fi
export VWC=$vwc VWC_RUN_DIR=$run_dir
array_job=$(sbatch --parsable --array="$array" --output="$run_dir/logs/eval-%A_%a.out" \
  "$here/eval.sbatch")
array_job=${array_job%%;*}  # "id;cluster" on a federation
merge_job=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$run_dir/logs/merge-%j.out" "$here/merge-eval.sbatch")
echo "submit-eval: shards: job $array_job (array $array), merge: job ${merge_job%%;*} -> $run_dir/report" >&2
echo "$array_job ${merge_job%%;*}"
