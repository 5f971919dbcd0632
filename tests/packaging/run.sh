#!/usr/bin/env bash
# Packaging tests (issue 16): the `npm pack` tarball of pkg/ installed into a fresh copy of
# tests/packaging/project (its pinned tools installed by `npm ci` from the committed lock; one
# install folder for all the consumers, to keep CI time down), then
# `node --test packaging.test.mjs` there: Vite 8 (build and dev server) with a worker, webpack 5,
# esbuild, Vitest, a Node server bundle, Node ESM and CommonJS, and tsc --strict with
# `module: nodenext` and with `moduleResolution: bundler` + `lib: ["es2022"]` (see the test file).
# Needs pkg/ built (scripts/build-pkg.sh) and /usr/bin/chromium. KEEP_WORK=1 keeps the folder.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
[ -f pkg/package.json ] || { echo '[packaging] pkg/ is not built: run bash scripts/build-pkg.sh' >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/parafoil-packaging-XXXXXX")
if [ "${KEEP_WORK:-}" = 1 ]; then echo "[packaging] work folder: $WORK" >&2; else trap 'rm -rf "$WORK"' EXIT; fi
cp -r tests/packaging/project/. "$WORK/"
rm -rf "$WORK/node_modules" "$WORK/out"
NPM_FLAGS=(--no-audit --no-fund --loglevel=error --prefer-offline)
export npm_config_update_notifier=false
t0=$SECONDS
(cd "$WORK" && npm ci "${NPM_FLAGS[@]}")
tarball=$(cd "$WORK" && npm pack "$ROOT/pkg" --pack-destination "$WORK" "${NPM_FLAGS[@]}" | tail -n 1)
(cd "$WORK" && npm install --no-save "${NPM_FLAGS[@]}" "./$tarball")
echo "[packaging] npm ci + tarball install: $((SECONDS - t0))s" >&2
PARAFOIL_ROOT=$ROOT node --test --test-concurrency=1 "$WORK/packaging.test.mjs"
echo "[packaging] all: $((SECONDS - t0))s" >&2
