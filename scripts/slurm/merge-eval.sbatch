#!/usr/bin/env bash
# The merge of a sharded `vwc eval` sweep: every shard's report.json into RUN_DIR/report, the same
# report as the unsharded run's apart from the recorded times (vwc report merge). Submitted by
# scripts/slurm/submit-eval.sh with --dependency=afterok on the array job.
#
# Resources, measured: merging the 4 shards of the whole library took 0.42 s wall and 76 MB max
# RSS (/usr/bin/time -v; it reads JSON and copies the worst frames' pictures), so 1 CPU, 256 MB
# and 5 minutes are plenty for hundreds of shards.
#SBATCH --job-name=vwc-eval-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=256M
#SBATCH --time=00:05:00
set -euo pipefail
: "${VWC:?VWC: the vwc binary (set by submit-eval.sh)}"
: "${VWC_RUN_DIR:?VWC_RUN_DIR: the run folder (set by submit-eval.sh)}"
shards=$(<"$VWC_RUN_DIR/shard_count")
reports=()
for ((i = 0; i < shards; ++i)); do reports+=("$VWC_RUN_DIR/shards/$i/report.json"); done
exec "$VWC" report merge "${reports[@]}" --report "$VWC_RUN_DIR/report"
