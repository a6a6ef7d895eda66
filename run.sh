#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, and open RheoShape on the bundled default scenario.
set -euo pipefail
cd "$(dirname "$0")"
scripts/deps.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"  # Qt wants one; root sessions often have none
chmod 0700 "$XDG_RUNTIME_DIR"
cmake --preset release >/dev/null
# Only the two programs: the tests and benchmarks are ./test.sh's business (and minutes of compiling).
cmake --build --preset release --target rheoshape rheoshape-cli
scenario=resources/scenarios/default.json
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec build/release/app/rheoshape "$scenario"
fi
echo "No display: running the default scenario headless instead."
build/release/app/rheoshape-cli run "$scenario" --out build/release/default-run
