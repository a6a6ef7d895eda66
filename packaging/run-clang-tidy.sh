#!/usr/bin/env bash
# clang-tidy on the engine (core/*.cpp, and through them the core/*.h headers) with the checks of the
# top-level .clang-tidy, using the compile commands of a configured build folder. Fails on ANY warning:
# a finding is fixed or, when it is a false positive, silenced where it occurs with a NOLINT(check)
# comment that says why.
#
#   packaging/run-clang-tidy.sh BUILD_DIR [FILE.cpp...]
#
# BUILD_DIR must have compile_commands.json (the top-level CMakeLists.txt turns it on). Without FILEs, every
# core/*.cpp is checked. JOBS (default 2) files are checked at a time; CLANG_TIDY picks the binary.
set -u

if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [FILE.cpp...]" >&2
  exit 2
fi
build=$(realpath -m "$1")
shift
source_dir=$(cd "$(dirname "$0")/.." && pwd)
clang_tidy=${CLANG_TIDY:-clang-tidy}
jobs=${JOBS:-2}

if ! command -v "$clang_tidy" >/dev/null; then
  echo "error: $clang_tidy not found (apt-get install clang-tidy)" >&2
  exit 2
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "error: $build/compile_commands.json missing: configure the build folder first" >&2
  exit 2
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  files=("$source_dir"/core/*.cpp)
fi

# A file the compilation database does not know (added after the last configure) would be checked with
# no include paths and fail with confusing errors: configure again once, then insist.
not_in_database() {
  local f abs
  for f in "${files[@]}"; do
    abs=$(realpath "$f")
    grep -qF "\"file\": \"$abs\"" "$build/compile_commands.json" || echo "$abs"
  done
}
if [ -n "$(not_in_database)" ]; then
  echo "new sources since the last configure: re-running cmake on $build"
  cmake "$build" >/dev/null || exit 2
fi
missing=$(not_in_database)
if [ -n "$missing" ]; then
  echo "error: not in $build/compile_commands.json (not built by this build folder?): $missing" >&2
  exit 2
fi

logs=$(mktemp -d /tmp/rheoshape-clang-tidy.XXXXXX)
trap 'rm -rf "$logs"' EXIT

echo "$("$clang_tidy" --version | grep -m1 -i version) on ${#files[@]} files, $jobs at a time"
# --warnings-as-errors makes clang-tidy's exit status report any finding; each file's output goes to its
# own log so that parallel runs do not interleave.
# shellcheck disable=SC2016  # the script in single quotes is expanded by the inner sh
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} sh -c '
  log="$1/$(basename "$2").log"
  if "$3" -p "$4" --quiet --warnings-as-errors="*" "$2" >"$log" 2>&1; then
    echo "  clean: $2"
  else
    echo "  FINDINGS: $2"
    : >"$log.failed"
  fi' sh "$logs" {} "$clang_tidy" "$build"

failed_files=$(find "$logs" -name '*.failed' | wc -l)
# clang-tidy prints "N warnings generated." even when every one is in a system header and suppressed:
# show only what is ours.
cat "$logs"/*.log | grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' \
  | grep -v -E '^Suppressed [0-9]+ warnings' | grep -v -E '^Use -header-filter=' | sed '/^$/d' || true
findings=$(cat "$logs"/*.log | grep -E ': (warning|error): ' | sort -u | wc -l)
echo "clang-tidy: $findings distinct findings in $failed_files of ${#files[@]} files"
[ "$failed_files" -eq 0 ]
