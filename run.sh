#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, and open RheoShape on the bundled default scenario.
set -euo pipefail
cd "$(dirname "$0")"
scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
scenario=resources/scenarios/default.json
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec build/release/app/rheoshape "$scenario"
fi
echo "No display: running the default scenario headless instead."
build/release/app/rheoshape-cli run "$scenario" --out build/release/default-run
