#!/usr/bin/env bash
# clang-tidy on the engine (core/*.cpp, and through them the core/*.h headers) with the checks of the
# top-level .clang-tidy, using the compile commands of a configured build folder. Fails on ANY warning:
# a finding is fixed or, when it is a false positive, silenced where it occurs with a NOLINT(check)
# comment that says why.
#
#   packaging/run-clang-tidy.sh BUILD_DIR [FILE.cpp...]
#
# BUILD_DIR must have compile_commands.json (the top-level CMakeLists.txt turns it on). Without FILEs, every
# core/*.cpp is checked. CLANG_TIDY picks the binary.
#
# The files are checked in JOBS (default 2) batches at a time, each batch one translation unit that includes
# its files (a unity build): clang-tidy's matchers walk the whole AST, Eigen's and the standard library's
# included, so one file at a time spent most of its time on the same headers again (177 s for core/ against
# 34 s). Findings still name the file and line they are in, and NOLINT comments work as before.
# - File-local names (anonymous namespaces) must be distinct across core/*.cpp: a clash is a redefinition
#   error here, and a same-named overload would silently take another file's calls.
# - Outside its main file clang does not warn about unused file-local functions and variables: the builds,
#   which compile each file alone with -Wall -Werror, catch those.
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
if ! [[ $jobs =~ ^[1-9][0-9]*$ ]]; then
  echo "error: JOBS must be a whole number >= 1, got '$jobs'" >&2
  exit 2
fi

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
  # The batches are compiled with the core's flags, and only core/ files count in the header filter.
  core_dir=$(realpath "$source_dir/core")  # physical, as realpath gives the files
  for f in "${files[@]}"; do
    case "$(realpath -m "$f")" in
      "$core_dir"/*.cpp) ;;
      *) echo "error: $f: only core/*.cpp files are checked" >&2; exit 2 ;;
    esac
  done
  mapfile -t files < <(printf '%s\n' "${files[@]}" | xargs -n1 realpath | sort -u)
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

# Every core file has the same flags: the first file's command, compiling a batch instead. Without the
# precompiled header (core/CMakeLists.txt): a GCC build's is no PCH file to clang, and the batches include
# the headers themselves.
first=$(realpath "${files[0]}")
command=$(grep -B1 -F "\"file\": \"$first\"" "$build/compile_commands.json" | sed -n 's/^ *"command": "\(.*\)",$/\1/p' |
  head -n 1 | sed -E 's/ -o [^ ]+ -c [^ ]+$//; s/ -Winvalid-pch//; s/ (-Xclang )?-include(-pch)? (-Xclang )?[^ ]*cmake_pch[^ ]*//g')
if [ -z "$command" ]; then
  echo "error: no compile command for $first in $build/compile_commands.json" >&2
  exit 2
fi
batches=$jobs
[ "${#files[@]}" -lt "$batches" ] && batches=${#files[@]}
{
  echo "["
  for ((b = 0; b < batches; ++b)); do
    unit="$logs/batch$b.cpp"
    for ((k = b; k < ${#files[@]}; k += batches)); do
      echo "#include \"$(realpath "${files[k]}")\"  // NOLINT(bugprone-suspicious-include)" >>"$unit"
    done
    [ "$b" -gt 0 ] && echo ","
    echo "{\"directory\": \"$logs\", \"command\": \"$command -c $unit\", \"file\": \"$unit\"}"
  done
  echo "]"
} >"$logs/compile_commands.json"

echo "$("$clang_tidy" --version | grep -m1 -i version) on ${#files[@]} files in $batches batches"
# --warnings-as-errors makes clang-tidy's exit status report any finding; each batch's output goes to its
# own log so that parallel runs do not interleave. The config is the source tree's (the batches are not in
# it), and the header filter lets the batches' .cpp files count as well as core/*.h.
# shellcheck disable=SC2016  # the script in single quotes is expanded by the inner sh
for ((b = 0; b < batches; ++b)); do echo "$logs/batch$b.cpp"; done | xargs -P "$jobs" -I{} sh -c '
  log="$1/$(basename "$2").log"
  if "$3" -p "$1" --config-file="$4/.clang-tidy" --header-filter="/core/[^/]*\.(h|cpp)$" --quiet \
    --warnings-as-errors="*" "$2" >"$log" 2>&1; then
    echo "  clean: $(grep -c . "$2") files: $(sed -E "s|.*/core/([^\"]*)\".*|\1|" "$2" | tr "\n" " ")"
  else
    echo "  FINDINGS in: $(sed -E "s|.*/core/([^\"]*)\".*|\1|" "$2" | tr "\n" " ")"
    : >"$log.failed"
  fi' sh "$logs" {} "$clang_tidy" "$source_dir"

failed_batches=$(find "$logs" -name '*.failed' | wc -l)
# clang-tidy prints "N warnings generated." even when every one is in a system header and suppressed:
# show only what is ours.
cat "$logs"/*.log | grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' \
  | grep -v -E '^Suppressed [0-9]+ warnings' | grep -v -E '^Use -header-filter=' | sed '/^$/d' || true
findings=$(cat "$logs"/*.log | grep -E ': (warning|error): ' | sort -u | wc -l)
echo "clang-tidy: $findings distinct findings in $failed_batches of $batches batches (${#files[@]} files)"
[ "$failed_batches" -eq 0 ]
