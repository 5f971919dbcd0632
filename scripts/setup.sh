#!/usr/bin/env bash
# Idempotent set-up: everything the build and the tests need, installed by the project itself.
# Quick when already done: each step checks before it installs. Safe without a TTY (CI).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
WASM_BINDGEN_VERSION=0.2.130
TOOLS=$ROOT/.tools

log() { printf '[setup] %s\n' "$*" >&2; }
if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
APT_UPDATED=
apt_install() {
  log "apt-get install $*"
  if [ -z "$APT_UPDATED" ]; then $SUDO apt-get update -qq; APT_UPDATED=1; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

# 1. Rust: the wasm target and the fmt/clippy components for the machine's toolchain.
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rustup target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
for component in rustfmt clippy; do
  if ! rustup component list --installed | grep -q "^$component"; then
    log "adding rustup component $component"
    rustup component add "$component"
  fi
done

# 2. wasm-bindgen-cli at exactly the version Cargo.toml pins, cached in .tools/.
#    Not --locked: the registry mirror lacks a version its lock file pins; cargo resolves anew.
have=$("$TOOLS/bin/wasm-bindgen" --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$WASM_BINDGEN_VERSION" ] || [ ! -x "$TOOLS/bin/wasm-bindgen-test-runner" ]; then
  log "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION into .tools/ (a few minutes, once)"
  # Without default features: no TLS stack (rustls and ring); the test runner only talks HTTP
  # to a local WebDriver. opt-level 2 and no debug info: a shorter build on a fresh machine.
  CARGO_PROFILE_RELEASE_OPT_LEVEL=2 CARGO_PROFILE_RELEASE_DEBUG=false \
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --root "$TOOLS" --force \
    --no-default-features
fi

# 3. Node and npm (normally present; Debian's as a fallback), then the npm packages from the
#    committed lock file (binaryen for wasm-opt, playwright-core, typescript).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  apt_install nodejs npm
fi
if [ ! -f node_modules/.package-lock.json ] || ! cmp -s package-lock.json node_modules/.setup-lock; then
  log "installing npm packages (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error
  cp package-lock.json node_modules/.setup-lock
fi

# 4. GNU parallel, the engine the campaign-shard tests (tests/cli_shards.rs) run shards on.
if ! command -v parallel >/dev/null 2>&1; then
  apt_install parallel
fi

# 5. Debian's Chromium and ChromeDriver (same version) for the browser tests.
if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
  apt_install chromium chromium-driver
fi
log "ready"
