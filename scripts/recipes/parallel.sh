#!/usr/bin/env bash
# A sharded campaign and a sharded study through GNU parallel (README, "Campaigns and studies
# past one machine"): one machine, or many over SSH with --sshlogin.
#
#   scripts/recipes/parallel.sh SCENARIO.json RUNS SHARDS [WINDS_DIR]
#       e.g. scripts/recipes/parallel.sh examples/p1-constant-wind.json 1000 8 tests/data/soundings
#   HOSTS=host1,host2 scripts/recipes/parallel.sh …   # over SSH: every host needs `parafoil` on
#       its PATH and the scenario (and soundings) at the same path; records come back with
#       --return and are removed there with --cleanup.
#
# Each job is one shard: `--shard auto/N` reads the index from PARAFOIL_SHARD_INDEX; a shard
# whose records file already holds its runs of the same campaign is skipped, so rerunning the
# same command after an interruption flies only what is missing. `--threads 1` per shard and
# one job per core (-j N) give the scaling the README's cost model measures.
set -euo pipefail
SCENARIO=${1:?scenario file}
RUNS=${2:-1000}
SHARDS=${3:-$(nproc)}
WINDS=${4:-}
PARAFOIL=${PARAFOIL:-parafoil}
OUT=${OUT:-records}
mkdir -p "$OUT"
SSH=()
if [ -n "${HOSTS:-}" ]; then
  SSH=(--sshlogin "$HOSTS" --transferfile "$SCENARIO" --return "$OUT/{}.json" --cleanup)
fi
seq 0 $((SHARDS - 1)) | parallel --will-cite --halt now,fail=1 --joblog "$OUT/campaign.joblog" \
  "${SSH[@]}" -j "${JOBS:-$(nproc)}" \
  "mkdir -p $OUT && PARAFOIL_SHARD_INDEX={} $PARAFOIL montecarlo $SCENARIO --runs $RUNS --threads 1 --shard auto/$SHARDS --records $OUT/{}.json"
"$PARAFOIL" merge "$OUT"/[0-9]*.json >"$OUT/campaign.txt"
echo "campaign report: $OUT/campaign.txt (what ran where: $OUT/campaign.joblog)"
if [ -n "$WINDS" ]; then
  mkdir -p "$OUT/study"
  seq 0 $((SHARDS - 1)) | parallel --will-cite --halt now,fail=1 --joblog "$OUT/study.joblog" \
    -j "${JOBS:-$(nproc)}" \
    "$PARAFOIL study $SCENARIO --winds $WINDS --runs ${STUDY_RUNS:-20} --threads 1 --shard {}/$SHARDS --records $OUT/study/{}.json"
  "$PARAFOIL" merge --csv "$OUT/study.csv" "$OUT"/study/[0-9]*.json
  echo "study rows: $OUT/study.csv (what ran where: $OUT/study.joblog)"
fi
