#!/usr/bin/env bash
# Builds the npm package into pkg/ (build output, git-ignored):
#   cargo (release, wasm32) → wasm-bindgen (web + nodejs) → wasm-opt -Oz (npm binaryen) →
#   pkg/package.json (dual exports) + pkg/README.md (from scripts/pkg-README.md).
# Needs scripts/setup.sh to have run (wasm-bindgen in .tools/bin, binaryen in node_modules).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
WASM_BINDGEN_VERSION=0.2.130
WASM_BINDGEN=$ROOT/.tools/bin/wasm-bindgen
WASM_OPT=$ROOT/node_modules/.bin/wasm-opt
TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
OUT=$ROOT/pkg

log() { printf '[build-pkg] %s\n' "$*" >&2; }
die() { printf '[build-pkg] error: %s\n' "$*" >&2; exit 1; }

have=$("$WASM_BINDGEN" --version 2>/dev/null | awk '{print $2}' || true)
[ "$have" = "$WASM_BINDGEN_VERSION" ] ||
  die "need wasm-bindgen $WASM_BINDGEN_VERSION in .tools/bin (found '${have:-none}'); run bash scripts/setup.sh"
[ -x "$WASM_OPT" ] || die "need npm binaryen's wasm-opt in node_modules/.bin; run bash scripts/setup.sh"

version=$(awk '/^\[package\]/{p=1;next} /^\[/{p=0} p && $1=="version"{gsub(/"/,"",$3); print $3; exit}' Cargo.toml)
[ -n "$version" ] || die "could not read the package version from Cargo.toml"

log "cargo build --release --target wasm32-unknown-unknown --lib"
cargo build --release --target wasm32-unknown-unknown --lib
WASM=$TARGET_DIR/wasm32-unknown-unknown/release/parafoil_planner.wasm
[ -f "$WASM" ] || die "cargo did not produce $WASM"

rm -rf "$OUT"
mkdir -p "$OUT"
log "wasm-bindgen $WASM_BINDGEN_VERSION --target web / --target nodejs"
"$WASM_BINDGEN" --target web --out-dir "$OUT/web" "$WASM"
"$WASM_BINDGEN" --target nodejs --out-dir "$OUT/node" "$WASM"
printf '{\n  "type": "commonjs"\n}\n' >"$OUT/node/package.json"

for f in "$OUT/web/parafoil_planner_bg.wasm" "$OUT/node/parafoil_planner_bg.wasm"; do
  # Enable exactly the features the module declares in its target_features section.
  features=$("$WASM_OPT" --print-features "$f" -o /dev/null | tr '\n' ' ')
  before=$(wc -c <"$f")
  # shellcheck disable=SC2086 # word splitting of the feature flags is intended
  "$WASM_OPT" -Oz $features "$f" -o "$f.opt"
  mv "$f.opt" "$f"
  log "wasm-opt -Oz ${f#"$ROOT"/}: $before → $(wc -c <"$f") bytes"
done

node "$ROOT/scripts/write-pkg-json.mjs" "$OUT" "$version"
sed "s/@VERSION@/$version/g" scripts/pkg-README.md >"$OUT/README.md"

size=$(wc -c <"$OUT/web/parafoil_planner_bg.wasm")
gz=$(gzip -9 -c "$OUT/web/parafoil_planner_bg.wasm" | wc -c)
echo "pkg/ built: parafoil-planner@$version, wasm $size bytes ($((size / 1024)) KiB, gzip -9 $gz bytes)"
