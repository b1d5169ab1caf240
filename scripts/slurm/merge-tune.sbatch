#!/usr/bin/env bash
# The merge of a split `vwc tune` search: every part into RUN_DIR/tuned.yaml and
# RUN_DIR/tuned.search.json, the files the single-machine `vwc tune` writes, byte for byte
# (vwc tune merge: the choice, then the held-out run of the chosen and the base set). Submitted
# by scripts/slurm/submit-tune.sh with --dependency=afterok on the array job.
#
# Resources, measured: the held-out run is two sweeps of every method on the test seeds; for the
# whole library, every frame, test seeds 4-6, --jobs 2 it took 300 s wall (148 s CPU) and 147 MB
# max RSS (/usr/bin/time -v, 2-core machine at load ~10 from other work). So: 2 CPUs, 512 MB,
# 30 min (6x: the held-out seeds are the option most likely to grow).
#SBATCH --job-name=vwc-tune-merge
#SBATCH --cpus-per-task=2
#SBATCH --mem=512M
#SBATCH --time=00:30:00
set -euo pipefail
: "${VWC:?VWC: the vwc binary (set by submit-tune.sh)}"
: "${VWC_RUN_DIR:?VWC_RUN_DIR: the run folder (set by submit-tune.sh)}"
tasks=$(<"$VWC_RUN_DIR/task_count")
parts=()
for ((k = 0; k < tasks; ++k)); do parts+=("$VWC_RUN_DIR/parts/$k"); done
exec "$VWC" tune merge "${parts[@]}" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$VWC_RUN_DIR/tuned.yaml"
