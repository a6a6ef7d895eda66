#!/usr/bin/env bash
# Install test of the Debian package (issue 5): builds the .deb from a build folder, installs it the way a
# user does (dpkg -i; as root, which CI is), runs the INSTALLED programs on a bundled scenario, and removes
# the package again, checking that every file it brought is gone. Prints "N passed, N failed" at the end
# and exits non-zero on any failure.
#
#   packaging/test-install.sh BUILD_DIR
#
# BUILD_DIR is configured here (tests and benchmarks off) if it is not configured yet. Not root, or
# RHEOSHAPE_INSTALL_MODE=prefix: the package is unpacked into a fresh temporary prefix instead
# (dpkg-deb -x), its programs run from there, and the dpkg -i / dpkg -r steps are skipped.
# RHEOSHAPE_RUN_TIMEOUT (seconds, default 600) bounds each run of an installed program.
# shellcheck disable=SC2317  # check, trap and the helpers call functions indirectly
set -u

if [ $# -ne 1 ]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build=$(realpath -m "$1")
source_dir=$(cd "$(dirname "$0")/.." && pwd)
run_timeout=${RHEOSHAPE_RUN_TIMEOUT:-600}
jobs=${JOBS:-2}

passed=0
failed=0
skipped=0
pass() { echo "PASS: $*"; passed=$((passed + 1)); }
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
skip() { echo "SKIP: $*"; skipped=$((skipped + 1)); }
# check DESCRIPTION COMMAND...: one test, passed when COMMAND succeeds.
check() {
  local what=$1
  shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
finish() {
  [ "$skipped" -gt 0 ] && echo "($skipped skipped)"
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
  exit $?
}

work=$(mktemp -d /tmp/rheoshape-install-test.XXXXXX)
installed_by_us=0
cleanup() {
  # An interrupted test must not leave the package on the machine.
  if [ "$installed_by_us" -eq 1 ] && dpkg -s rheoshape >/dev/null 2>&1; then
    dpkg -r rheoshape >/dev/null 2>&1
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The one place the version is written: project(VERSION) of the top-level CMakeLists.txt.
version=$(sed -n 's/^project(RheoShape VERSION \([0-9][0-9.]*\).*/\1/p' "$source_dir/CMakeLists.txt")
if [ -z "$version" ]; then
  fail "project version found in $source_dir/CMakeLists.txt"
  finish
fi
echo "Project version: $version"

mode=dpkg
if [ "${RHEOSHAPE_INSTALL_MODE:-}" = prefix ] || [ "$(id -u)" -ne 0 ]; then
  mode=prefix
fi
echo "Install mode: $mode"

# --- 1. Build the package ------------------------------------------------------------------------------
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "Configuring $build"
  cmake -S "$source_dir" -B "$build" -DCMAKE_BUILD_TYPE=Release -DRHEOSHAPE_TESTS=OFF -DRHEOSHAPE_BENCH=OFF \
    >"$work/configure.log" 2>&1 || { tail -n 40 "$work/configure.log"; }
fi
arch=$(dpkg --print-architecture)
deb="$build/rheoshape_${version}_${arch}.deb"
rm -f "$deb"
echo "Building the package (cmake --build $build --target package)"
if cmake --build "$build" --target package -j"$jobs" >"$work/package.log" 2>&1 && [ -f "$deb" ]; then
  pass "cpack made $(basename "$deb")"
else
  tail -n 40 "$work/package.log"
  fail "cpack made $(basename "$deb")"
  finish
fi

# --- 2. What the package says about itself --------------------------------------------------------------
field() { dpkg-deb -f "$deb" "$1"; }
check "package name is rheoshape" test "$(field Package)" = rheoshape
check "package version $(field Version) is the project version $version" test "$(field Version)" = "$version"
depends=$(field Depends)
echo "Depends: $depends"
for dep in qt6-qpa-plugins fonts-dejavu-core libc6 libqt6widgets6; do
  check "Depends names $dep" grep -Eq "(^|, )$dep( |,|$)" <<<"$depends"
done

# Every regular file of the package, as an absolute path.
dpkg-deb --fsys-tarfile "$deb" | tar -t | sed -n 's|^\./|/|p' | grep -v '/$' >"$work/files.txt"
expected_files=(
  /usr/bin/rheoshape
  /usr/bin/rheoshape-cli
  /usr/share/applications/org.rheoshape.RheoShape.desktop
  /usr/share/icons/hicolor/scalable/apps/org.rheoshape.RheoShape.svg
  /usr/share/metainfo/org.rheoshape.RheoShape.metainfo.xml
  /usr/share/mime/packages/org.rheoshape.RheoShape.xml
  /usr/share/man/man1/rheoshape.1.gz
  /usr/share/man/man1/rheoshape-cli.1.gz
  /usr/share/rheoshape/scenarios/default.json
  /usr/share/doc/rheoshape/changelog.gz
)
for f in "${expected_files[@]}"; do
  check "package contains $f" grep -qxF "$f" "$work/files.txt"
done

# --- 3. The desktop files are valid (checked on the unpacked package, no root needed) --------------------
unpacked="$work/unpacked"
dpkg-deb -x "$deb" "$unpacked"
if command -v desktop-file-validate >/dev/null; then
  check "desktop-file-validate accepts the .desktop entry" \
    desktop-file-validate "$unpacked/usr/share/applications/org.rheoshape.RheoShape.desktop"
else
  skip "desktop-file-validate not installed (apt-get install desktop-file-utils)"
fi
if command -v appstreamcli >/dev/null; then
  check "appstreamcli validates the metainfo" \
    appstreamcli validate --no-net "$unpacked/usr/share/metainfo/org.rheoshape.RheoShape.metainfo.xml"
else
  skip "appstreamcli not installed (apt-get install appstream)"
fi
desktop_entry="$unpacked/usr/share/applications/org.rheoshape.RheoShape.desktop"
check "the .desktop entry opens files with 'rheoshape %f'" grep -qx 'Exec=rheoshape %f' "$desktop_entry"
check "the .desktop entry declares the scenario MIME type" \
  grep -qx 'MimeType=application/x-rheoshape-scenario;' "$desktop_entry"
if command -v xmllint >/dev/null; then
  check "the MIME definition and the icon are well-formed XML" xmllint --noout \
    "$unpacked/usr/share/mime/packages/org.rheoshape.RheoShape.xml" \
    "$unpacked/usr/share/icons/hicolor/scalable/apps/org.rheoshape.RheoShape.svg"
else
  skip "xmllint not installed (apt-get install libxml2-utils)"
fi
for page in rheoshape rheoshape-cli; do
  gz="$unpacked/usr/share/man/man1/$page.1.gz"
  check "man page $page.1.gz is gzip" gzip -t "$gz"
  if command -v groff >/dev/null; then
    # groff -ww warns about every questionable construct; a clean page prints nothing.
    check "man page $page.1 formats without warnings" \
      test -z "$(gzip -dc "$gz" | groff -man -ww -z 2>&1)"
  else
    skip "groff not installed: man page $page.1 not formatted"
  fi
done

if command -v lintian >/dev/null; then
  # Errors only: its warnings and notes (hardening flags, for one) are the build's business.
  lintian_errors=$(lintian "$deb" 2>/dev/null | grep '^E: ')
  [ -n "$lintian_errors" ] && echo "$lintian_errors"
  check "lintian finds no errors in the package" test -z "$lintian_errors"
else
  skip "lintian not installed: Debian policy not checked"
fi

# --- 4. Install ---------------------------------------------------------------------------------------
if [ "$mode" = dpkg ]; then
  root=""
  echo "Installing with dpkg -i"
  if ! dpkg -i "$deb" >"$work/dpkg-i.log" 2>&1; then
    # Missing dependencies leave the package unconfigured; apt completes it, as a user's system would.
    cat "$work/dpkg-i.log"
    echo "dpkg -i failed; trying apt-get -f install"
    apt-get -f install -y >"$work/apt.log" 2>&1 || tail -n 20 "$work/apt.log"
  fi
  installed_by_us=1
  check "dpkg reports rheoshape installed" \
    test "$(dpkg-query -W -f='${Status} ${Version}' rheoshape 2>/dev/null)" = "install ok installed $version"
else
  root="$work/prefix"
  echo "Unpacking into the fresh prefix $root"
  check "the package unpacks into a fresh prefix" dpkg-deb -x "$deb" "$root"
fi

missing=0
while read -r f; do
  [ -f "$root$f" ] || { echo "  missing: $root$f"; missing=$((missing + 1)); }
done <"$work/files.txt"
check "all $(wc -l <"$work/files.txt") files of the package are installed" test "$missing" -eq 0
for exe in rheoshape rheoshape-cli; do
  check "$exe finds every shared library it needs" \
    test -z "$(ldd "$root/usr/bin/$exe" 2>&1 | grep 'not found')"
done

if [ "$mode" = dpkg ]; then
  # The dpkg triggers of shared-mime-info and desktop-file-utils must have picked the files up.
  if command -v update-mime-database >/dev/null; then
    check "the MIME database knows application/x-rheoshape-scenario" \
      test -f /usr/share/mime/application/x-rheoshape-scenario.xml
    if command -v gio >/dev/null; then
      printf '{\n  "format": "rheoshape-scenario",\n  "version": 1\n}\n' >"$work/task.json"
      printf '{"unrelated": true}\n' >"$work/other.json"
      cp "$work/other.json" "$work/named.rheoshape.json"
      content_type() { gio info -a standard::content-type "$1" 2>/dev/null | sed -n 's/.*content-type: //p'; }
      check "a *.json scenario is recognised by its content" \
        test "$(content_type "$work/task.json")" = application/x-rheoshape-scenario
      check "a *.rheoshape.json file is recognised by its name" \
        test "$(content_type "$work/named.rheoshape.json")" = application/x-rheoshape-scenario
      check "other JSON files stay application/json" \
        test "$(content_type "$work/other.json")" = application/json
    else
      skip "gio not installed: MIME sniffing not checked"
    fi
  else
    skip "shared-mime-info not installed: MIME registration not checked"
  fi
  if command -v update-desktop-database >/dev/null; then
    check "the desktop database maps the scenario type to RheoShape" \
      grep -q '^application/x-rheoshape-scenario=.*org.rheoshape.RheoShape.desktop' \
      /usr/share/applications/mimeinfo.cache
  else
    skip "desktop-file-utils not installed: desktop database not checked"
  fi
fi

# --- 5. The installed programs ------------------------------------------------------------------------
cli="$root/usr/bin/rheoshape-cli"
gui="$root/usr/bin/rheoshape"
scenario="$root/usr/share/rheoshape/scenarios/default.json"
runtime_dir="$work/xdg-runtime"
mkdir -m 0700 "$runtime_dir"
# Headless Qt (shared/notes/toolchain.md, pitfalls 4 and 9).
qt_env=(env QT_QPA_PLATFORM=offscreen XDG_RUNTIME_DIR="$runtime_dir" DBUS_SESSION_BUS_ADDRESS=disabled:)

# The version is the last word of the first line --version prints, and it must be the project's.
version_of() { "${qt_env[@]}" timeout 60 "$1" --version 2>/dev/null | head -n 1 | awk '{print $NF}'; }
for exe in "$cli" "$gui"; do
  v=$(version_of "$exe")
  check "$(basename "$exe") --version prints $version (got '${v}')" test "$v" = "$version"
done

# has_columns FILE COLUMNS: the header line of FILE is COLUMNS, or COLUMNS followed by more columns.
has_columns() {
  local header
  header=$(head -n 1 "$1" 2>/dev/null)
  [ "$header" = "$2" ] || [ "${header#"$2",}" != "$header" ]
}

# check_results WHAT DIR: the four result files of a run (issue 2), with the documented content.
check_results() {
  local what=$1 dir=$2
  for f in timeseries.csv forces.csv shapes.csv summary.json; do
    check "$what wrote a non-empty $f" test -s "$dir/$f"
  done
  # The documented columns come first; later issues may append columns (pick-and-place adds the pose).
  check "$what: timeseries.csv starts with the documented columns" \
    has_columns "$dir/timeseries.csv" "t_s,rms_error_m,area_m2,area_error_m2,boundary_error_m"
  check "$what: forces.csv starts with the documented columns" \
    has_columns "$dir/forces.csv" "t_s,contact,angle_deg,fx_N,fy_N,f_N"
  check "$what: shapes.csv starts with the documented columns" \
    has_columns "$dir/shapes.csv" "kind,index,x_m,y_m"
  check "$what: summary.json says status ok" grep -Eq '"status" *: *"ok"' "$dir/summary.json"
  # The run went to 1 s and not beyond: its last sample lies in [0.9, 1] s.
  local last
  last=$(tail -n 1 "$dir/timeseries.csv" 2>/dev/null | cut -d, -f1)
  check "$what: the time series ends at 1 s (last t_s = ${last:-none})" \
    awk -v t="${last:-x}" 'BEGIN { exit !(t ~ /^[0-9.eE+-]+$/ && t + 0 >= 0.9 && t + 0 <= 1.000001) }'
}

out_cli="$work/out-cli"
echo "Running: $cli run $scenario --out $out_cli --t-end 1"
timeout "$run_timeout" "$cli" run "$scenario" --out "$out_cli" --t-end 1 >"$work/cli.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || tail -n 20 "$work/cli.log"
check "installed rheoshape-cli run exits 0 (got $rc)" test "$rc" -eq 0
check_results "rheoshape-cli run" "$out_cli"

out_gui="$work/out-gui"
echo "Running: QT_QPA_PLATFORM=offscreen $gui --scenario $scenario --run-to 1 --export $out_gui"
"${qt_env[@]}" timeout "$run_timeout" "$gui" --scenario "$scenario" --run-to 1 --export "$out_gui" \
  >"$work/gui.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || tail -n 20 "$work/gui.log"
check "installed rheoshape --export exits 0 offscreen (got $rc; 124 = timed out)" test "$rc" -eq 0
check_results "rheoshape --export" "$out_gui"

# --- 6. Remove ----------------------------------------------------------------------------------------
if [ "$mode" = dpkg ]; then
  echo "Removing with dpkg -r"
  check "dpkg -r rheoshape succeeds" dpkg -r rheoshape
  check "dpkg no longer lists rheoshape as installed" \
    test -z "$(dpkg-query -W -f='${Status}' rheoshape 2>/dev/null | grep -v 'not-installed')"
  installed_by_us=0
  left=0
  while read -r f; do
    [ -e "$f" ] && { echo "  left behind: $f"; left=$((left + 1)); }
  done <"$work/files.txt"
  check "every file of the package is gone" test "$left" -eq 0
  check "/usr/share/rheoshape is gone" test ! -e /usr/share/rheoshape
  if command -v update-mime-database >/dev/null; then
    check "the MIME database forgot application/x-rheoshape-scenario" \
      test ! -e /usr/share/mime/application/x-rheoshape-scenario.xml
  fi
else
  skip "dpkg -i / dpkg -r not exercised (not root, or RHEOSHAPE_INSTALL_MODE=prefix)"
fi

finish
