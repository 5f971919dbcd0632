#!/usr/bin/env bash
# Every test suite, in order, stopping at the first failure:
#   structure check (module cycles, layers, file sizes: scripts/check-structure.sh) · setup ·
#   fmt · clippy (native, and wasm32 for the wasm-only code) · rustdoc with -D warnings ·
#   native tests, optimised (--profile fast: one native build serves every test, the 1,000-case
#   planner acceptance gates, the experiment protocol tests and the 2,000-case property test
#   among them; `cargo test` in the dev profile skips the gates) · wasm tests in Node · wasm
#   tests in headless Chromium · package build · npm consumer test, the page's unit tests (tests/js/) and its type check (`// @ts-check`
#   modules under tsc --noEmit -p www/jsconfig.json, and the pure modules with noImplicitAny too:
#   www/jsconfig.pure.json) · packaging tests (the tarball in fresh
#   bundler, Node and TypeScript projects) · browser e2e test.
# The structure check needs only python3 and runs first; then scripts/setup.sh (quick when
# everything is installed).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
export PATH=$ROOT/.tools/bin:$PATH
CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver}

if [ -t 1 ]; then B=$'\033[1m' RED=$'\033[1;31m' GREEN=$'\033[1;32m' N=$'\033[0m'; else B= RED= GREEN= N=; fi
START=$SECONDS
DONE=()
CURRENT=
banner() { printf '\n%s==> [%d/%d] %s%s\n' "$B" "$1" "$TOTAL" "$2" "$N"; }
on_exit() {
  status=$?
  if [ $status -ne 0 ] && [ -n "$CURRENT" ]; then
    printf '\n%sFAILED at stage "%s" (exit %d) after %ds; passed before it: %s%s\n' "$RED" \
      "$CURRENT" "$status" "$((SECONDS - START))" "${DONE[*]:-none}" "$N" >&2
  fi
}
trap on_exit EXIT

STAGES=(
  "structure (module cycles, layers, file sizes)|bash scripts/check-structure.sh"
  "setup|bash scripts/setup.sh"
  "fmt|cargo fmt --check"
  "clippy|cargo clippy --all-targets -- -D warnings"
  "clippy wasm32 (src/wasm.rs + tests/wasm.rs, with the ts feature of the package build)|cargo clippy --target wasm32-unknown-unknown --lib --test wasm --features ts -- -D warnings"
  "rustdoc warnings|env RUSTDOCFLAGS='-D warnings' cargo doc --no-deps"
  "native tests, optimised (fast profile: with the acceptance gates, the experiment protocol and the 2,000-case property test)|env ROBUSTNESS_CASES=${ROBUSTNESS_CASES:-2000} cargo test --profile fast"
  "wasm tests (Node)|cargo test --target wasm32-unknown-unknown --test wasm"
  "wasm tests (headless Chromium)|env WASM_BINDGEN_USE_BROWSER=1 CHROMEDRIVER=$CHROMEDRIVER cargo test --target wasm32-unknown-unknown --test wasm"
  "build pkg|bash scripts/build-pkg.sh"
  "npm consumer test + page unit tests + page type check (tsc over www/js, types from pkg/web)|node --test tests/consumer/consumer.test.mjs tests/js/*.test.mjs && node_modules/.bin/tsc --noEmit -p www/jsconfig.json && node_modules/.bin/tsc --noEmit -p www/jsconfig.pure.json"
  "packaging tests (bundlers + Node + tsc)|bash tests/packaging/run.sh"
  "browser e2e test|node --test tests/e2e/*.test.mjs"
)
TOTAL=${#STAGES[@]}

i=0
for entry in "${STAGES[@]}"; do
  i=$((i + 1))
  CURRENT=${entry%%|*}
  cmd=${entry#*|}
  banner "$i" "$CURRENT: $cmd"
  t0=$SECONDS
  eval "$cmd"
  DONE+=("$CURRENT ($((SECONDS - t0))s)")
done
CURRENT=

printf '\n%sALL %d STAGES PASSED in %ds:%s %s\n' "$GREEN" "$TOTAL" "$((SECONDS - START))" "$N" "$(IFS=,; echo "${DONE[*]}" | sed 's/,/, /g')"
