#!/usr/bin/env bash
# The main job so far, headless: installs and builds as needed, then in one Blender batch run imports a
# walking clip with the add-on (printing its gait analysis), tunes the procedural walk to its steadiest
# gait cycle, adds the tuned set to the scene's gait library, and saves the .blend. Then it queries the
# shipped default library for a longer, higher step and writes that walk as BVH on the clip's skeleton.
# Then the walk along a path (the paper's Fig. 3), headless: it generates the stepping-stone sample
# scene (sample_scenes/generate.py), bakes the walk along its path onto its rig with the default
# library (batch command bake), saves stepping_stones.blend and renders a Workbench preview (frames,
# a contact sheet and a strobe picture) into preview/.
# Output goes to out/demo/ (or $WALKTUNE_DEMO_OUT).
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

echo "demo: import, tune and library in Blender -> $OUT/demo.blend"
blender -b --factory-startup --python-exit-code 1 --python addon/walktune/batch.py -- \
  import "$CLIP" tune library build -o "$OUT/demo_library.json" --save "$OUT/demo.blend"

echo "demo: default library query (step 0.80 m, height 0.14 m) -> $OUT/query_walk.bvh"
"$ROOT/scripts/walktune" library query addon/walktune/data/default_library.json \
  --step-length 0.80 --step-height 0.14 -o "$OUT/query_params.json" > "$OUT/query.txt"
sed -n '1,7p' "$OUT/query.txt"
echo "(all 194 interpolated parameters: $OUT/query.txt)"
"$ROOT/scripts/walktune" synth --params "$OUT/query_params.json" --skeleton "$CLIP" --cycles 3 \
  -o "$OUT/query_walk.bvh"
echo "demo: wrote $OUT/demo.blend, $OUT/demo_library.json, $OUT/query_walk.bvh"

echo "demo: stepping-stone scene, baked headless with the default library -> $OUT/stepping_stones.blend"
blender -b --factory-startup --python-exit-code 1 --python sample_scenes/generate.py -- "$OUT/scenes" \
  stepping_stones | grep '^sample_scenes'
blender -b "$OUT/scenes/stepping_stones.blend" --factory-startup --python-exit-code 1 \
  --python addon/walktune/batch.py -- bake --rig walker --path path --save "$OUT/stepping_stones.blend" \
  | grep '^walktune bake'

echo "demo: Workbench preview of the baked walk -> $OUT/preview/"
render_preview() {  # "$@": a command to run Blender under (none, or xvfb-run).
  "$@" blender -b "$OUT/stepping_stones.blend" --factory-startup --python-exit-code 1 \
    --python sample_scenes/render_preview.py -- "$OUT/preview" | grep '^render_preview'
}
# Workbench needs an OpenGL context; when Blender finds no display for one, give it a virtual one.
render_preview || { echo "demo: rendering without a display failed; retrying under xvfb-run"; render_preview xvfb-run -a; }
echo "demo: wrote $OUT/stepping_stones.blend and $OUT/preview/ (docs/stepping_stones.png is its strobe.png)"
