#!/usr/bin/env bash
# Builds the fuzz targets, replays every saved crashing input (fuzz/regressions/TARGET/*), then runs each
# target for a bounded time from a seed corpus made from the bundled scenarios. Any new crashing, hanging
# or memory-exhausting input is copied into fuzz/regressions/TARGET/ so that it is kept and replayed from
# then on. Exits non-zero when a saved input still fails or a new one was found.
#
#   fuzz/run.sh SECONDS [TARGET...]
#
# SECONDS is the fuzzing time of each target (0: only build and replay). TARGETs default to all three.
# FUZZ_BUILD_DIR (default build/fuzz) is configured with clang++ if needed; JOBS (default 2) builds.
# RHEOSHAPE_FUZZ_STRICT=1 is passed through (fuzz/fuzz_support.h: stricter expectations).
set -u

if [ $# -lt 1 ] || ! [[ $1 =~ ^[0-9]+$ ]]; then
  echo "usage: $0 SECONDS [fuzz_scenario|fuzz_mesh|fuzz_shape...]" >&2
  exit 2
fi
seconds=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/.." && pwd)
build=$(realpath -m "${FUZZ_BUILD_DIR:-$source_dir/build/fuzz}")
jobs=${JOBS:-2}
if [ $# -gt 0 ]; then targets=("$@"); else targets=(fuzz_scenario fuzz_mesh fuzz_shape); fi
corpus="$here/corpus"
regressions="$here/regressions"

# --- Build ----------------------------------------------------------------------------------------------
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$source_dir" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DRHEOSHAPE_FUZZ=ON -DRHEOSHAPE_GUI=OFF -DRHEOSHAPE_TESTS=OFF -DRHEOSHAPE_BENCH=OFF || exit 2
fi
cmake --build "$build" -j"$jobs" --target "${targets[@]}" make_seeds || exit 2

# The sanitizers abort on their first report, with a stack trace (libFuzzer then saves the input).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Per input: 10 s is far beyond any honest parse (milliseconds); 2 GB is beyond any sane mesh.
fuzz_limits=(-timeout=10 -rss_limit_mb=2048)

# --- Seed corpus, made again every run from resources/scenarios/ (not committed: fuzz/.gitignore) ---------
scenarios=("$source_dir"/resources/scenarios/*.json)
mkdir -p "$corpus/fuzz_scenario" "$corpus/fuzz_mesh" "$corpus/fuzz_shape"
cp "${scenarios[@]}" "$corpus/fuzz_scenario/"
"$build/fuzz/make_seeds" "$corpus/fuzz_mesh" "$corpus/fuzz_shape" "${scenarios[@]}" || exit 2
# A dictionary of the scenario format's keys and words helps the mutations make well-formed documents.
dict="$corpus/scenario.dict"
{
  for token in '{' '}' '[' ']' ':' ',' '"' 'true' 'false' 'null' '1e308' '-0' 'NaN' '1e-320'; do
    printf '"%s"\n' "${token//\"/\\\"}"
  done
  grep -ohE '"[A-Za-z_][A-Za-z0-9_]*"' "${scenarios[@]}" | sort -u | sed 's/"/\\"/g; s/^/"/; s/$/"/'
  printf '"%s"\n' '\"nodes\"' '\"elements\"' '\"boundary\"' '\"file\"'
} >"$dict"

failures=0

# --- Replay the kept crashing inputs --------------------------------------------------------------------
for t in "${targets[@]}"; do
  [ -d "$regressions/$t" ] || continue
  for input in "$regressions/$t"/*; do
    [ -f "$input" ] || continue
    if "$build/fuzz/$t" "${fuzz_limits[@]}" "$input" >"$build/fuzz/replay.log" 2>&1; then
      echo "replay $t $(basename "$input"): passes"
    else
      echo "replay $t $(basename "$input"): STILL FAILS"
      grep -m 5 -E 'ERROR|BUG|SUMMARY|runtime error' "$build/fuzz/replay.log" | sed 's/^/    /'
      failures=$((failures + 1))
    fi
  done
done

# --- Fuzz -----------------------------------------------------------------------------------------------
if [ "$seconds" -gt 0 ]; then
  for t in "${targets[@]}"; do
    artifacts="$build/fuzz/artifacts/$t"
    rm -rf "$artifacts"
    mkdir -p "$artifacts"
    extra=()
    [ "$t" != fuzz_shape ] && extra=(-dict="$dict")
    echo "fuzzing $t for $seconds s"
    "$build/fuzz/$t" -max_total_time="$seconds" "${fuzz_limits[@]}" -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "${extra[@]}" "$corpus/$t" >"$build/fuzz/$t.log" 2>&1
    rc=$?
    grep -E '^stat::(number_of_executed_units|peak_rss_mb|new_units_added)' "$build/fuzz/$t.log" | sed 's/^/    /'
    found=0
    for a in "$artifacts"/*; do
      [ -f "$a" ] || continue
      mkdir -p "$regressions/$t"
      cp "$a" "$regressions/$t/"
      echo "  NEW $(basename "$a") -> fuzz/regressions/$t/$(basename "$a")"
      found=$((found + 1))
    done
    if [ "$found" -gt 0 ] || [ "$rc" -ne 0 ]; then
      grep -m 8 -E 'ERROR|BUG|SUMMARY|runtime error|Test unit written' "$build/fuzz/$t.log" | sed 's/^/    /'
      echo "  $t: FAILED (exit $rc), log: $build/fuzz/$t.log"
      failures=$((failures + 1))
    else
      echo "  $t: no crash"
    fi
  done
fi

if [ "$failures" -gt 0 ]; then
  echo "fuzz: $failures failure(s)"
  exit 1
fi
echo "fuzz: all clean"
