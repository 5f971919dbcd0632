#!/usr/bin/env bash
# Set up if needed, build pkg/, and serve the demo page on 127.0.0.1 (PORT env, default 8080).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-pkg.sh
echo "open the page at the URL below (Ctrl-C to stop)"
exec node scripts/serve.mjs --port "${PORT:-8080}"
