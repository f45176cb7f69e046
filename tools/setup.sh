#!/usr/bin/env bash
# Installs what thermo needs from Debian 12's archive (idempotent; silent when
# everything is already there), then configures and builds into $BUILD_DIR.
# Usage: tools/setup.sh [extra cmake args...]   (env: BUILD_DIR, BUILD_TYPE, BUILD_TARGET, JOBS)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(cmake ninja-build g++ pkg-config
  libembree-dev libeigen3-dev libopencv-dev libosmesa6-dev libceres-dev
  libgtest-dev libbenchmark-dev libnanoflann-dev libyaml-cpp-dev
  nlohmann-json3-dev libcli11-dev chromium
  slurm-wlm munge)  # slurm-wlm, munge: the `slurm` test (tests/slurm/) runs a local cluster

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
JOBS=${JOBS:-2}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "$@" >/dev/null
# BUILD_TARGET (default all): e.g. unit_tests, what `ctest -L unit` runs.
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${BUILD_TARGET:-all}" -- -k 0 \
  >"$BUILD_DIR/build.log" 2>&1 || {
  grep -E "error|Error" -m 40 "$BUILD_DIR/build.log" >&2
  echo "setup: build failed; full log in $BUILD_DIR/build.log" >&2
  exit 1
}
