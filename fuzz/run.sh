#!/usr/bin/env bash
# Builds the fuzz targets, replays every saved crashing input (fuzz/regressions/TARGET/*), then runs each
# target for a bounded time from a seed corpus made from the bundled scenarios. A crashing, hanging or
# memory-exhausting input is copied into fuzz/regressions/TARGET/, one per distinct failure (by its
# sanitizer summary), so that it is kept and replayed from then on. Exits non-zero when a saved input
# still fails or a new failure was found.
#
#   fuzz/run.sh SECONDS [TARGET...]
#
# SECONDS is the fuzzing time of each target (0: only build and replay). TARGETs default to all three.
# FUZZ_BUILD_DIR (default build/fuzz) is configured with clang++ if needed; JOBS (default 2) builds.
# RHEOSHAPE_FUZZ_STRICT=1 is passed through (fuzz/fuzz_support.h: stricter expectations); its failing
# inputs are kept in fuzz/regressions/strict/TARGET/ and replayed only in strict mode.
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
# Strict mode's findings break requirements on messages, not memory safety: kept (and replayed) apart.
[ "${RHEOSHAPE_FUZZ_STRICT:-}" = 1 ] && regressions="$here/regressions/strict"

# --- Build ----------------------------------------------------------------------------------------------
if [ ! -f "$build/CMakeCache.txt" ]; then
  # Line tables are all a sanitizer's stack trace needs; full debug information took longer to build.
  cmake -S "$source_dir" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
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
# What a failing input does, as one line without addresses or process ids: two inputs with the same
# signature are the same bug, and only the first is kept.
signature() {
  grep -m 1 -E '^SUMMARY: |^==== .*: BUG: ' "$1" | sed -E 's/==[0-9]+==//g; s/0x[0-9a-f]+//g; s/ +in *$//'
}
known_signatures="$build/fuzz/known-signatures.txt"
: >"$known_signatures"

# --- Replay the kept crashing inputs --------------------------------------------------------------------
# Strict mode replays the default mode's inputs too: what fails there fails in strict mode as well.
replay_dirs=("$regressions")
[ "$regressions" != "$here/regressions" ] && replay_dirs=("$here/regressions" "$regressions")
for t in "${targets[@]}"; do
  inputs=()
  for d in "${replay_dirs[@]}"; do
    [ -d "$d/$t" ] && inputs+=("$d/$t"/*)
  done
  for input in "${inputs[@]}"; do
    [ -f "$input" ] || continue
    log="$build/fuzz/replay.log"
    if "$build/fuzz/$t" "${fuzz_limits[@]}" "$input" >"$log" 2>&1; then
      echo "replay $t ${input#"$here"/}: passes"
    else
      echo "replay $t ${input#"$here"/}: STILL FAILS"
      grep -m 3 -E 'BUG|runtime error|ERROR: (Address|Leak|libFuzzer)' "$log" | sed 's/^/    /'
      echo "$t $(signature "$log")" >>"$known_signatures"
      failures=$((failures + 1))
    fi
  done
done

# --- Fuzz -----------------------------------------------------------------------------------------------
# Fork mode with the ignore_* options goes on after a failure, so a bounded run reports every bug it
# reaches, not only the first (a known failure must not hide a new one).
if [ "$seconds" -gt 0 ]; then
  for t in "${targets[@]}"; do
    artifacts="$build/fuzz/artifacts/$t"
    rm -rf "$artifacts"
    mkdir -p "$artifacts"
    extra=()
    [ "$t" != fuzz_shape ] && extra=(-dict="$dict")
    echo "fuzzing $t for $seconds s"
    "$build/fuzz/$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -max_total_time="$seconds" \
      "${fuzz_limits[@]}" -artifact_prefix="$artifacts/" "${extra[@]}" "$corpus/$t" >"$build/fuzz/$t.log" 2>&1
    rc=$?
    grep -E '^#[0-9]+: cov: ' "$build/fuzz/$t.log" | tail -n 1 | sed 's/^/    /'
    new=0
    for a in "$artifacts"/*; do
      case "$a" in *.replay.log) continue ;; esac
      [ -f "$a" ] || continue
      log="$a.replay.log"
      if "$build/fuzz/$t" "${fuzz_limits[@]}" "$a" >"$log" 2>&1; then
        echo "  $(basename "$a") did not fail again when replayed (a timeout under load?): not kept"
        continue
      fi
      sig="$t $(signature "$log")"
      if grep -qxF "$sig" "$known_signatures"; then
        continue  # another input for a failure already kept
      fi
      echo "$sig" >>"$known_signatures"
      mkdir -p "$regressions/$t"
      cp "$a" "$regressions/$t/"
      echo "  NEW $(basename "$a") -> ${regressions#"$source_dir"/}/$t/$(basename "$a")"
      grep -m 3 -E 'BUG|runtime error|ERROR: (Address|Leak|libFuzzer)' "$log" | sed 's/^/      /'
      new=$((new + 1))
    done
    found=$(find "$artifacts" -type f ! -name '*.replay.log' | wc -l)
    # With failing inputs, a non-zero exit is theirs (a crash in the last job as time ran out).
    if [ "$rc" -ne 0 ] && [ "$found" -eq 0 ]; then
      tail -n 20 "$build/fuzz/$t.log"
      echo "  $t: the fuzzer itself failed (exit $rc), log: $build/fuzz/$t.log"
      failures=$((failures + 1))
    elif [ "$found" -gt 0 ]; then
      echo "  $t: $found failing inputs, $new new distinct failure(s), log: $build/fuzz/$t.log"
      failures=$((failures + new))
      # A known failure reached again is already counted by its replay above.
    else
      echo "  $t: no failure"
    fi
  done
fi

if [ "$failures" -gt 0 ]; then
  echo "fuzz: $failures failure(s)"
  exit 1
fi
echo "fuzz: all clean"
