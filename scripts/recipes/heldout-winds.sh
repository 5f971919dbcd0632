#!/usr/bin/env bash
# The paper experiment over winds that are not the sounding set it was tuned on (issue 19): the
# seven real files of tests/data/wind-formats in formats other than the set's (29 profiles). Left
# out: the FB winds-aloft samples (forecasts with no level below 3,000 ft MSL: nothing of the
# winds a 360 m drop flies through) and the constructed IGRA 2 derived sample (not real).
# Usage: scripts/recipes/heldout-winds.sh [RUNS] [SEED] [GUIDANCES] [extra `parafoil paper` args…]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-500}; seed=${2:-1}; guidance=${3:-paper,adaptive}
shift $(( $# < 3 ? $# : 3 ))
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for f in bufkit-rap-oun.buf igra2-usm00070026-data.txt open-meteo-pressure-levels-kmh.json \
  spc-raw-oax-2014061619.txt iem-raob-single.json uwyo-text-metpy-jan20.txt \
  uwyo-text-metpy-oun-2011052212.txt; do
  cp "tests/data/wind-formats/$f" "$dir/"
done
cargo run --quiet --profile fast -- paper --soundings "$dir" --runs "$runs" --seed "$seed" \
  --guidance "$guidance" "$@"
