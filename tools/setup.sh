#!/usr/bin/env bash
# Installs what thermo needs from Debian 12's archive and the report's three.js
# from the npm registry (idempotent; silent when everything is already there),
# then configures and builds into $BUILD_DIR.
# Usage: tools/setup.sh [extra cmake args...]
#   env: BUILD_DIR, BUILD_TYPE, BUILD_TARGET, JOBS; SETUP_FUZZ=1 also installs
#   clang-14 and libclang-rt-14-dev (libFuzzer), which only tools/fuzz.sh needs
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(cmake ninja-build g++ pkg-config
  libembree-dev libeigen3-dev libopencv-dev libosmesa6-dev libceres-dev
  libgtest-dev libbenchmark-dev libnanoflann-dev libyaml-cpp-dev
  nlohmann-json3-dev libcli11-dev chromium
  slurm-wlm munge)  # slurm-wlm, munge: the `slurm` test (tests/slurm/) runs a local cluster
# The libFuzzer build of tools/test.sh's opt-in fuzz phase (tools/fuzz.sh).
[ "${SETUP_FUZZ:-0}" = 1 ] && PACKAGES+=(clang-14 libclang-rt-14-dev)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm build the report's 3D viewer (tools/report_assets); Debian's
# nodejs and npm unless a node with its own npm is installed.
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

# three.js and esbuild at the versions package-lock.json pins, into
# tools/report_assets/node_modules (git-ignored); skipped when that lock file
# is already installed (its hash is kept in node_modules/.thermo-lock.sha256).
assets=tools/report_assets
lock_hash=$(sha256sum "$assets/package-lock.json" | cut -d' ' -f1)
if [ "$(cat "$assets/node_modules/.thermo-lock.sha256" 2>/dev/null)" != "$lock_hash" ]; then
  echo "setup: npm ci in $assets" >&2
  (cd "$assets" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  echo "$lock_hash" >"$assets/node_modules/.thermo-lock.sha256"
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
