#!/usr/bin/env bash
# One shard of a `vwc eval` sweep: task i of a Slurm array job runs `vwc eval ARGS --shard i/N`
# into RUN_DIR/shards/i (issue 15). Submitted by scripts/slurm/submit-eval.sh, which writes
# RUN_DIR/eval.args (the eval arguments, NUL-separated) and RUN_DIR/shard_count (N) and exports
# VWC (the vwc binary) and VWC_RUN_DIR. A rerun of a failed task is safe: vwc writes the shard's
# folder whole or not at all and replaces only a folder it marked as its own (sim/atomic_output.h).
#
# Resources, from a measured shard (README, "Sweeps on a cluster"): the whole library at every
# frame, all four methods, one seed, as shard 0 of 4 with --jobs 1 took 236 s wall and 432 MB
# max RSS (/usr/bin/time -v, 2-core machine at load ~2); a shard's cost grows with its frames
# and seeds, and memory with --jobs (one simulator a thread). --time and --mem below leave
# about 2.5x headroom for that shard; give more with sbatch's own options for larger shards.
#SBATCH --job-name=vwc-eval
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:10:00
set -euo pipefail
: "${VWC:?VWC: the vwc binary (set by submit-eval.sh)}"
: "${VWC_RUN_DIR:?VWC_RUN_DIR: the run folder (set by submit-eval.sh)}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with --array=0-(N-1)}"
shards=$(<"$VWC_RUN_DIR/shard_count")
mapfile -d '' -t args <"$VWC_RUN_DIR/eval.args"
mkdir -p "$VWC_RUN_DIR/shards"
# one thread a CPU Slurm gave us (vwc's default is one per core of the node)
exec "$VWC" eval "${args[@]}" --shard "$SLURM_ARRAY_TASK_ID/$shards" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --report "$VWC_RUN_DIR/shards/$SLURM_ARRAY_TASK_ID"
