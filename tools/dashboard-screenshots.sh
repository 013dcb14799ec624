#!/usr/bin/env bash
# Writes the screenshots of docs/dashboard.md (docs/img/dashboard-*.png) from the real daemon in
# Debian's Chromium. Builds what it needs in BUILD (default: build, configured with the dashboard).
#   tools/dashboard-screenshots.sh [BUILD]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" --target somaplan-daemon adept-sim dashboard
node "$root/tests/dashboard/screenshots.mjs" --daemon "$build/bin/somaplan-daemon" \
  --adept-sim "$build/bin/adept-sim" \
  --dashboard "$build/dashboard" --node-modules "$build/dashboard-stage/node_modules" \
  --out "$root/docs/img"
