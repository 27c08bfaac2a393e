#!/usr/bin/env bash
# Runs every test suite: GoogleTest (CTest), pytest on the bpy-free Python, pytest inside `blender -b`,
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

echo "=== pytest inside blender -b"
blender -b --factory-startup --python-exit-code 1 --python tests/blender/run.py -- tests/blender -q \
  -p no:cacheprovider 2>&1 | tee "$LOG_DIR/blender.log"
[ "${PIPESTATUS[0]}" -eq 0 ] || failed_suites+=(blender)
count_pytest "$LOG_DIR/blender.log"

if [ "$FUZZ_SECONDS" -gt 0 ] && [ -x "$ROOT/scripts/fuzz.sh" ]; then
  echo "=== fuzz: BVH reader for ${FUZZ_SECONDS}s"
  if "$ROOT/scripts/fuzz.sh" "$FUZZ_SECONDS"; then passed=$((passed + 1)); else failed=$((failed + 1)); failed_suites+=(fuzz); fi
fi

echo
if ((${#failed_suites[@]})); then echo "walktune tests: FAILED suites: ${failed_suites[*]}"; fi
echo "tests: $passed passed, $failed failed, $skipped skipped"
((${#failed_suites[@]} == 0))
