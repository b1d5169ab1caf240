#!/usr/bin/env bash
# The merge of a split `vwc tune` search: every part into RUN_DIR/tuned.yaml and
# RUN_DIR/tuned.search.json, the files the single-machine `vwc tune` writes, byte for byte
# (vwc tune merge: the choice, then the held-out run of the chosen and the base set). Submitted
# by scripts/slurm/submit-tune.sh with --dependency=afterok on the array job.
#
# Resources: the held-out run is two sweeps of every method on the test seeds; for the whole
# library, every frame, test seeds 4-6 that is about 2 x 3 x 4 / (3 x 1) = 8 trials' work with
# one thread, so it asks for 2 CPUs and the time of ~4 trials.
#SBATCH --job-name=vwc-tune-merge
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
set -euo pipefail
: "${VWC:?VWC: the vwc binary (set by submit-tune.sh)}"
: "${VWC_RUN_DIR:?VWC_RUN_DIR: the run folder (set by submit-tune.sh)}"
tasks=$(<"$VWC_RUN_DIR/task_count")
parts=()
for ((k = 0; k < tasks; ++k)); do parts+=("$VWC_RUN_DIR/parts/$k"); done
exec "$VWC" tune merge "${parts[@]}" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$VWC_RUN_DIR/tuned.yaml"
