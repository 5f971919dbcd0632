#!/usr/bin/env bash
# A sharded campaign as a Slurm job array (README, "Campaigns and studies past one machine").
# Not run on this project's machine (no Slurm here); written to the documented sbatch
# interface. Submit the shards, then the merge once they all succeeded:
#
#   jid=$(sbatch --parsable --array=0-63 scripts/recipes/slurm-array.sh SCENARIO.json 64000 64)
#   sbatch --dependency=afterok:$jid --wrap "parafoil merge records/*.json > campaign.txt"
#
# `--shard auto/N` reads SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN, so --array=1-64
# works too). A resubmitted array skips every shard whose records file is already complete.
#SBATCH --job-name=parafoil-campaign
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=records/slurm-%A_%a.out
set -euo pipefail
SCENARIO=${1:?scenario file}
RUNS=${2:?runs}
SHARDS=${3:?shards (the array size)}
mkdir -p records
parafoil montecarlo "$SCENARIO" --runs "$RUNS" --threads 1 --shard "auto/$SHARDS" \
  --records "records/$SLURM_ARRAY_TASK_ID.json"
