#!/usr/bin/env bash
# A part of a split `vwc tune` search: task k of K of a Slurm array job runs the trials
# k*B/K .. (k+1)*B/K - 1 of the budget B (`vwc tune ARGS --trials A-B`) into RUN_DIR/parts/k
# (issue 15). Each trial's draw depends only on (search seed, trial), so the parts are
# independent. Submitted by scripts/slurm/submit-tune.sh, which writes RUN_DIR/tune.args (the
# tune arguments with --budget, NUL-separated), RUN_DIR/budget and RUN_DIR/task_count and
# exports VWC and VWC_RUN_DIR. A rerun of a failed task is safe: the part's folder is written
# whole or not at all, replacing only a folder of vwc's.
#
# Resources, measured: one trial renders and scores every training scene and seed with the
# combined method; the whole library, every frame, training seeds 1-3, --jobs 1 took 90 s wall
# (44 s CPU) and 111 MB max RSS (/usr/bin/time -v, 2-core machine at load ~10 from other work).
# So: 1 CPU; 512 MB; 20 min, a part of up to 8 trials with 1.7x headroom (the default budget
# 24 in 3+ tasks). Larger parts: sbatch --time (or SBATCH_TIMELIMIT) overrides it.
#SBATCH --job-name=vwc-tune
#SBATCH --cpus-per-task=1
#SBATCH --mem=512M
#SBATCH --time=00:20:00
set -euo pipefail
: "${VWC:?VWC: the vwc binary (set by submit-tune.sh)}"
: "${VWC_RUN_DIR:?VWC_RUN_DIR: the run folder (set by submit-tune.sh)}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with --array=0-(K-1)}"
budget=$(<"$VWC_RUN_DIR/budget") tasks=$(<"$VWC_RUN_DIR/task_count")
mapfile -d '' -t args <"$VWC_RUN_DIR/tune.args"
k=$SLURM_ARRAY_TASK_ID
first=$((k * budget / tasks)) last=$(((k + 1) * budget / tasks - 1))
if ((last < first)); then
  echo "tune.sbatch: task $k of $tasks has no trial of the budget $budget" >&2
  exit 1
fi
mkdir -p "$VWC_RUN_DIR/parts"
exec "$VWC" tune "${args[@]}" --trials "$first-$last" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$VWC_RUN_DIR/parts/$k"
