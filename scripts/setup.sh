#!/usr/bin/env bash
# Installs the Debian packages walktune needs (when missing) and builds the native core, the Python
# module (for the Python that Blender embeds) and the tests. Safe to run again: it only rebuilds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${WALKTUNE_BUILD_DIR:-$ROOT/build}"

PACKAGES=(build-essential cmake ninja-build clang libclang-rt-14-dev blender libeigen3-dev libcgal-dev
          pybind11-dev googletest libgtest-dev python3-numpy python3-pytest python3-scipy python3-cmaes
          python3-matplotlib python3-distributed xvfb xauth)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "walktune setup: installing Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release ${WALKTUNE_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" --parallel "$(nproc)"
