#!/usr/bin/env bash
# Fuzzes the BVH reader with libFuzzer + ASan + UBSan for SECONDS (default 60).
#   scripts/fuzz.sh [SECONDS]
# Builds in build-fuzz/ with clang++ (Debian packages clang and libclang-rt-14-dev), seeds a temporary
# corpus from the project's BVH fixtures and, when present, from the hierarchies of ../shared/mocap/
# clips, and exits non-zero when the fuzzer finds a crash (the input is kept in fuzz-work/).
set -euo pipefail

seconds="${1:-60}"
case "$seconds" in
  ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;;
esac

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
cxx="${CXX_FUZZ:-clang++}"
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$cxx" -DWALKTUNE_BUILD_FUZZ=ON -DWALKTUNE_BUILD_PYTHON=OFF \
  -DWALKTUNE_BUILD_TESTS=OFF -DWALKTUNE_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target bvh_reader_fuzz

corpus="$(mktemp -d "${TMPDIR:-/tmp}/walktune-bvh-corpus.XXXXXX")"
trap 'rm -rf "$corpus"' EXIT

# Seeds from the shared clips: the hierarchy and the first three rows, with the frame count made to
# match, so that each seed is a valid file of realistic shape but small enough to mutate quickly.
mocap="$root/../shared/mocap"
if [ -d "$mocap" ]; then
  for clip in "$mocap"/*.bvh; do
    [ -e "$clip" ] || continue
    awk '
      rows && ++rows > 4 { exit }
      /^[ \t]*Frames:/ { print "Frames: 3"; next }
      { print }
      /^[ \t]*Frame Time:/ { rows = 1 }
    ' "$clip" > "$corpus/shared_$(basename "$clip")"
  done
else
  echo "fuzz.sh: ../shared/mocap not found; seeding from tests/data/bvh only"
fi
for f in "$root"/tests/data/bvh/valid/*.bvh "$root"/tests/data/bvh/malformed/*.bvh; do
  [ -e "$f" ] && cp "$f" "$corpus/$(basename "$(dirname "$f")")_$(basename "$f")"
done
echo "fuzz.sh: $(ls "$corpus" | wc -l) seeds, running for ${seconds}s"

mkdir -p "$root/fuzz-work"
"$build/native/fuzz/bvh_reader_fuzz" "$corpus" \
  -dict="$root/native/fuzz/bvh.dict" \
  -max_total_time="$seconds" \
  -max_len=65536 \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -print_final_stats=1 \
  -artifact_prefix="$root/fuzz-work/"
