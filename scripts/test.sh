#!/usr/bin/env bash
# Runs every test suite: GoogleTest (CTest), pytest on the bpy-free Python, the Blender suite inside
# `blender -b` and inside each bpy module environment (build/bpy-X.Y), the comparison of their bakes,
# and the BVH reader's fuzz target for a bounded time. Installs and builds first (scripts/setup.sh).
# Every suite runs even when an earlier one fails; the exit code is non-zero if any failed.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${WALKTUNE_BUILD_DIR:-$ROOT/build}"
FUZZ_SECONDS="${WALKTUNE_FUZZ_SECONDS:-60}"
LOG_DIR="$(mktemp -d)"
trap 'rm -rf "$LOG_DIR"' EXIT

"$ROOT/scripts/setup.sh" || { echo "walktune tests: set-up or build failed"; exit 1; }
PY="$(sed -n 's/^PYTHON_EXECUTABLE = "\(.*\)"$/\1/p' "$ROOT/addon/walktune/_build_info.py")"
cd "$ROOT"

failed_suites=()
passed=0
failed=0
skipped=0

count_pytest() {  # Adds the counts from a pytest summary line in file $1.
  local line
  line="$(grep -E '^(=+ )?[0-9]+ (passed|failed|skipped|error)' "$1" | tail -1)"
  for kind in passed failed skipped error errors; do
    n="$(echo "$line" | grep -oE "[0-9]+ $kind\b" | grep -oE '^[0-9]+' || true)"
    n="${n:-0}"
    case "$kind" in
      passed) passed=$((passed + n)) ;;
      skipped) skipped=$((skipped + n)) ;;
      *) failed=$((failed + n)) ;;
    esac
  done
}

echo "=== GoogleTest (ctest)"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" 2>&1 | tee "$LOG_DIR/ctest.log"
[ "${PIPESTATUS[0]}" -eq 0 ] || failed_suites+=(ctest)
# CMake 3.x says "100% tests passed, 0 tests failed out of N", 4.x drops the failed count when it is 0.
line="$(grep -E 'tests passed.* out of [0-9]+' "$LOG_DIR/ctest.log" | tail -1)"
total="$(echo "$line" | grep -oE 'out of [0-9]+' | grep -oE '[0-9]+' || echo 0)"
nfail="$(echo "$line" | grep -oE '[0-9]+ tests failed' | grep -oE '^[0-9]+' || echo 0)"
nskip="$(grep -cE '\*\*\*Skipped|Not Run' "$LOG_DIR/ctest.log" || true)"
passed=$((passed + total - nfail - nskip)); failed=$((failed + nfail)); skipped=$((skipped + nskip))

echo "=== pytest, bpy-free Python ($PY)"
PYTHONPATH="$ROOT/addon" "$PY" -m pytest tests/python -q -p no:cacheprovider 2>&1 | tee "$LOG_DIR/pytest.log"
[ "${PIPESTATUS[0]}" -eq 0 ] || failed_suites+=(pytest)
count_pytest "$LOG_DIR/pytest.log"

# Each Blender suite writes the bone heads of one stepping-stone bake here; they are compared at the end.
CROSS_DIR="$BUILD_DIR/cross_version"
rm -rf "$CROSS_DIR"; mkdir -p "$CROSS_DIR"
export WALKTUNE_CROSS_VERSION_DIR="$CROSS_DIR"
cross_versions=()
version_lines=()

blender_suite() {  # blender_suite LABEL VERSION COMMAND...: runs tests/blender/run.py with COMMAND.
  local label="$1" version="$2" start end log="$LOG_DIR/blender-$2.log"
  shift 2
  echo "=== pytest inside $label"
  start=$SECONDS
  "$@" tests/blender/run.py -- tests/blender -q -p no:cacheprovider 2>&1 | tee "$log"
  [ "${PIPESTATUS[0]}" -eq 0 ] || failed_suites+=("blender-$version")
  end=$SECONDS
  count_pytest "$log"
  cross_versions+=("$version")
  version_lines+=("Blender $version ($label): $(grep -E '^(=+ )?[0-9]+ (passed|failed|skipped|error)' "$log" | tail -1 | sed 's/=//g; s/^ *//; s/ *$//'), $((end - start)) s")
}

# Debian's Blender (the 3.x line, with a window under Xvfb), then each bpy module set up by setup.sh.
debian_version="$(blender --version 2>/dev/null | sed -n 's/^Blender \([0-9]*\.[0-9]*\).*/\1/p' | head -1)"
blender_suite "blender -b" "${debian_version:-3}" blender -b --factory-startup --python-exit-code 1 --python
for v in ${WALKTUNE_BPY_VERSIONS:-$(grep -v '^#' "$ROOT/scripts/bpy_versions")}; do
  blender_suite "the bpy module, build/bpy-$v" "$v" \
    env -u PYENV_VERSION -u PYENV_ROOT PYTHONPATH="$ROOT/addon" "$BUILD_DIR/bpy-$v/bin/python"
done

echo "=== the stepping-stone bake compared across Blender ${cross_versions[*]}"
WALKTUNE_CROSS_VERSIONS="${cross_versions[*]}" "$PY" -m pytest tests/cross_version -q -p no:cacheprovider 2>&1 \
  | tee "$LOG_DIR/cross.log"
[ "${PIPESTATUS[0]}" -eq 0 ] || failed_suites+=(cross-version)
count_pytest "$LOG_DIR/cross.log"

if [ "$FUZZ_SECONDS" -gt 0 ] && [ -x "$ROOT/scripts/fuzz.sh" ]; then
  echo "=== fuzz: BVH reader for ${FUZZ_SECONDS}s"
  if "$ROOT/scripts/fuzz.sh" "$FUZZ_SECONDS"; then passed=$((passed + 1)); else failed=$((failed + 1)); failed_suites+=(fuzz); fi
fi

echo
for line in "${version_lines[@]}"; do echo "$line"; done
if ((${#failed_suites[@]})); then echo "walktune tests: FAILED suites: ${failed_suites[*]}"; fi
echo "tests: $passed passed, $failed failed, $skipped skipped"
((${#failed_suites[@]} == 0))
