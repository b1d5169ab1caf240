# What scripts/slurm/submit-eval.sh and submit-tune.sh share (sourced, with `name` set): the
# checks of the run folder and the binary, and the submission of an array job with its merge.

# One line on stderr naming the script, exit 1.
Fail() {
  echo "$name: $*" >&2
  exit 1
}

# Checks --run-dir and --vwc, creates DIR/logs, and makes run_dir and vwc absolute (the jobs
# run elsewhere).
CheckRunFolder() {
  [[ -n $run_dir ]] || Fail "--run-dir is required"
  [[ -x $vwc ]] || Fail "$vwc: no vwc binary (build it, or give --vwc)"
  mkdir -p "$run_dir/logs"
  run_dir=$(cd "$run_dir" && pwd)
  vwc=$(cd "$(dirname "$vwc")" && pwd)/$(basename "$vwc")
}

# RefuseOptions "OPT ..." WHY ARGS...: fails on any of the options (as OPT or OPT=...) in ARGS,
# saying why.
RefuseOptions() {
  local options=$1 why=$2 a o
  shift 2
  for a in "$@"; do
    for o in $options; do
      [[ $a == "$o" || $a == "$o="* ]] && Fail "$a: $why"
    done
  done
  return 0
}

# SubmitWithMerge ARRAY TASK_SBATCH MERGE_SBATCH WHAT: the array job (tasks ARRAY), then the
# merge job once every task has succeeded; "ARRAY_JOB MERGE_JOB" on stdout, a line on stderr.
SubmitWithMerge() {
  local array=$1 task=$2 merge=$3 what=$4 array_job merge_job
  export VWC=$vwc VWC_RUN_DIR=$run_dir
  array_job=$(sbatch --parsable --array="$array" --output="$run_dir/logs/task-%A_%a.out" "$task")
  array_job=${array_job%%;*}  # "id;cluster" on a federation
  merge_job=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
    --output="$run_dir/logs/merge-%j.out" "$merge")
  merge_job=${merge_job%%;*}
  echo "$name: tasks: job $array_job (array $array), merge: job $merge_job -> $what" >&2
  echo "$array_job $merge_job"
}
