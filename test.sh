#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build with warnings as errors, run the whole test suite.
#   ./test.sh          release build (preset "ci")
#   ./test.sh --asan   AddressSanitizer + UBSan build (preset "asan")
set -euo pipefail
cd "$(dirname "$0")"
preset=ci
[ "${1:-}" = "--asan" ] && preset=asan
scripts/deps.sh
export QT_QPA_PLATFORM=offscreen
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 0700 "$XDG_RUNTIME_DIR"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
ctest --preset "$preset"
