#!/usr/bin/env bash
# Installs the Debian packages walktune needs (when missing) and builds the native core, the Python
# module (for the Python that Blender embeds) and the tests, and one Python environment per Blender
# release tested as the bpy module (build/bpy-X.Y: bpy==X.Y.*, pytest, numpy, from PyPI).
# Safe to run again: it only rebuilds, and installs into an environment only what is missing.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${WALKTUNE_BUILD_DIR:-$ROOT/build}"

PACKAGES=(build-essential cmake ninja-build clang libclang-rt-14-dev blender libeigen3-dev libcgal-dev
          pybind11-dev googletest libgtest-dev python3-numpy python3-pytest python3-scipy python3-cmaes
          python3-matplotlib python3-distributed python3-venv xvfb xauth)
# Blender releases tested as the bpy module (scripts/bpy_versions).
BPY_VERSIONS=(${WALKTUNE_BPY_VERSIONS:-$(grep -v '^#' "$ROOT/scripts/bpy_versions")})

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

# One environment per Blender release. Debian's python3 makes them: its 3.11 is the Python the native
# module is built for and the one these bpy wheels need.
for v in "${BPY_VERSIONS[@]}"; do
  venv="$BUILD_DIR/bpy-$v"
  if [ ! -x "$venv/bin/python" ]; then
    echo "walktune setup: creating $venv"
    /usr/bin/python3 -m venv "$venv"
  fi
  have="$("$venv/bin/python" -c 'import importlib.metadata as m; print(m.version("bpy"))' 2>/dev/null || true)"
  if [[ "$have" != "$v".* ]] || ! "$venv/bin/python" -c 'import pytest, numpy' 2>/dev/null; then
    echo "walktune setup: pip install bpy==$v.* pytest numpy into $venv${have:+ (had bpy $have)}"
    "$venv/bin/python" -m pip install -q --disable-pip-version-check "bpy==$v.*" pytest numpy
  else
    echo "walktune setup: $venv has bpy $have"
  fi
done
