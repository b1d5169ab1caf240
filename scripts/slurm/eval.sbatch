#!/usr/bin/env bash
# One shard of a `vwc eval` sweep: task i of a Slurm array job runs `vwc eval ARGS --shard i/N`
# into RUN_DIR/shards/i (issue 15). Submitted by scripts/slurm/submit-eval.sh, which writes
# RUN_DIR/eval.args (the eval arguments, NUL-separated) and RUN_DIR/shard_count (N) and exports
# VWC (the vwc binary) and VWC_RUN_DIR. A rerun of a failed task is safe: vwc writes the shard's
# folder whole or not at all and replaces only a folder it marked as its own (sim/atomic_output.h).
#
# Resources, measured (docs/cluster.md; /usr/bin/time -v on a 2-core machine at
# load ~10 from other work): the four shards of the whole library at every frame, all four
# methods, seed 1, --jobs 1, each 4 (scene, seed) units, took 10.2-15.7 s wall (6.3-9.0 s CPU)
# and 125-127 MB max RSS. So: 1 CPU; 512 MB (4x; memory grows with --jobs, one simulator a
# thread, not with the units); 30 min, a shard of up to ~450 units at the worst measured
# 3.9 s wall a unit (the library x 100 seeds = 1600 units fits in 4 shards). Larger shards:
# sbatch --time (or SBATCH_TIMELIMIT) overrides it.
#SBATCH --job-name=vwc-eval
#SBATCH --cpus-per-task=1
#SBATCH --mem=512M
#SBATCH --time=00:30:00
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
