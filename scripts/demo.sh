#!/usr/bin/env bash
# The main job, headless: installs and builds as needed, imports a walking clip into a .blend with the
# add-on and prints its gait analysis. Output goes to out/demo/ (or $WALKTUNE_DEMO_OUT).
# Uses ../shared/mocap/cmu_07_01_walk.bvh when that folder is beside the checkout; otherwise it first
# synthesises a walk on the project's own fixture skeleton, so a plain clone runs it too.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${WALKTUNE_DEMO_OUT:-$ROOT/out/demo}"
"$ROOT/scripts/setup.sh"
mkdir -p "$OUT"
cd "$ROOT"

CLIP="${1:-}"
if [ -z "$CLIP" ]; then
  if [ -f "$ROOT/../shared/mocap/cmu_07_01_walk.bvh" ]; then
    CLIP="$ROOT/../shared/mocap/cmu_07_01_walk.bvh"
  else
    echo "demo: ../shared/mocap not found; synthesising a walk on tests/data/bvh/skeletons/cmu_like.bvh"
    CLIP="$OUT/synth_walk.bvh"
    "$ROOT/scripts/walktune" synth --skeleton tests/data/bvh/skeletons/cmu_like.bvh --cycles 4 -o "$CLIP"
  fi
fi

echo "demo: importing $CLIP into $OUT/demo.blend"
blender -b --factory-startup --python-exit-code 1 --python addon/walktune/batch.py -- \
  import "$CLIP" --save "$OUT/demo.blend"
echo "demo: wrote $OUT/demo.blend"
