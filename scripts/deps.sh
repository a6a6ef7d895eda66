#!/usr/bin/env bash
# Installs the Debian packages RheoShape builds and runs with, if any is missing (needs root or sudo).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6opengl6-dev libxkbcommon-dev qt6-qpa-plugins
  libeigen3-dev libnlopt-cxx-dev libbox2d-dev nlohmann-json3-dev libsundials-dev libsuitesparse-dev
  libbenchmark-dev xvfb xauth imagemagick fonts-dejavu-core
  clang libclang-rt-14-dev clang-format clang-tidy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "Installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
