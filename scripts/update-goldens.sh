#!/usr/bin/env bash
# Rewrites the goldens fixture (tests/data/goldens.json) with the bits the current code produces,
# then reruns the native golden tests against it. Run it only when a change alters flight bits on
# purpose; the commit that carries the new fixture must say why the bits changed (ARCHITECTURE.md,
# "Goldens"). The wasm tests read the same file: `cargo test --target wasm32-unknown-unknown
# --test wasm` (scripts/test.sh) then proves wasm still agrees with native.
set -euo pipefail
cd "$(dirname "$0")/.."
FIXTURE=tests/data/goldens.json
LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT

# The golden tests print the value they computed before asserting it; a mismatch fails the test
# but the printed line is what we want.
cargo test --test closed_loop golden_flight_hash -- --nocapture >"$LOG" 2>&1 || true
cargo test --test montecarlo_acceptance golden_campaign_digest -- --nocapture >>"$LOG" 2>&1 || true
hash=$(sed -n 's/^golden flight: hash \([0-9a-f]\{16\}\) .*/\1/p' "$LOG" | head -1)
digest=$(sed -n 's/^golden campaign digest \(0x[0-9a-f]\{16\}\)$/\1/p' "$LOG" | head -1)
if [ -z "$hash" ] || [ -z "$digest" ]; then
  echo "update-goldens: the golden tests printed no value (a build or run error?):" >&2
  cat "$LOG" >&2
  exit 1
fi

python3 - "$FIXTURE" "$hash" "$digest" <<'PY'
import json, sys
path, flight_hash, digest = sys.argv[1:]
with open(path, encoding="utf-8") as f:
    goldens = json.load(f)
old = (goldens["flight"]["hash"], goldens["campaign"]["landing_digest"])
goldens["flight"]["hash"] = flight_hash
goldens["campaign"]["landing_digest"] = digest
with open(path, "w", encoding="utf-8") as f:
    json.dump(goldens, f, indent=2, ensure_ascii=False)
    f.write("\n")
print(f"flight hash      {old[0]} -> {flight_hash}{'' if old[0] != flight_hash else ' (unchanged)'}")
print(f"campaign digest  {old[1]} -> {digest}{'' if old[1] != digest else ' (unchanged)'}")
PY

cargo test --test closed_loop golden_flight_hash >/dev/null
cargo test --test montecarlo_acceptance golden_campaign_digest >/dev/null
echo "update-goldens: $FIXTURE rewritten and the native golden tests pass; explain the change in the commit message"
