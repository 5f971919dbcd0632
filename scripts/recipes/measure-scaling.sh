#!/usr/bin/env bash
# The measurements behind the README's cost model ("Campaigns and studies past one machine"):
# one campaign unsplit in 1 process, then in 2 and 4 shards through GNU parallel (one thread
# each), merged and compared byte for byte; the overhead of a shard (process start, scenario,
# records file) and of the merge; a study over the test soundings in 1 and 2 processes.
#   scripts/recipes/measure-scaling.sh [PARAFOIL_BINARY] [RUNS]
# Build first: cargo build --profile fast --bin parafoil (the binary defaults to target/fast/).
set -euo pipefail
cd "$(dirname "$0")/../.."
B=$(realpath "${1:-target/fast/parafoil}")
RUNS=${2:-200}
S=examples/p1-constant-wind.json
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
# wall OUT CMD…: runs CMD with stdout to OUT (stderr dropped), prints its wall time in s.
wall() { local out=$1; shift; /usr/bin/time -f %e -o "$W/t" "$@" >"$out" 2>/dev/null; cat "$W/t"; }
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)   cores: $(nproc)"
t1=$(wall "$W/unsplit.txt" "$B" montecarlo $S --runs "$RUNS" --threads 1)
echo "1 process : $RUNS drops in $t1 s"
for n in 2 4; do
  mkdir -p "$W/$n"
  tn=$(wall /dev/null parallel --will-cite -j "$n" "$B" montecarlo $S --runs "$RUNS" --threads 1 \
    --shard {}/"$n" --records "$W/$n/{}.json" ::: $(seq 0 $((n - 1))))
  tm=$(wall "$W/merged$n.txt" "$B" merge "$W/$n"/*.json)
  cmp "$W/unsplit.txt" "$W/merged$n.txt"
  echo "$n processes (parallel -j $n): $RUNS drops in $tn s, merge $tm s, merged report identical"
done
t0=$(wall /dev/null "$B" montecarlo $S --runs 1 --threads 1 --shard 0/1 --records "$W/one.json")
echo "a 1-drop shard (process, scenario, records): $t0 s"
ts1=$(wall "$W/study.csv" "$B" study $S --winds tests/data/soundings --runs 20 --threads 1)
rows=$(($(wc -l <"$W/study.csv") - 1))
mkdir -p "$W/st"
ts2=$(wall /dev/null parallel --will-cite -j 2 "$B" study $S --winds tests/data/soundings --runs 20 \
  --threads 1 --shard {}/2 --records "$W/st/{}.json" ::: 0 1)
"$B" merge "$W/st"/*.json | cmp - "$W/study.csv"
echo "study: $rows soundings x 20 drops: 1 process $ts1 s, 2 processes $ts2 s (merged CSV identical)"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
