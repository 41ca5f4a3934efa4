#!/usr/bin/env bash
# The whole test suite, as CI runs it; exits non-zero on the first stage that fails:
#   1. sets up and builds Dyson (build/), runs CTest there (GoogleTest, end-to-end runs, the
#      viewer in headless Chromium, the fuzz corpora replayed);
#   2. a short run of each libFuzzer target (scripts/fuzz.sh, clang, build-fuzz/);
#   3. the suite again under AddressSanitizer + UndefinedBehaviorSanitizer (build-sanitize/).
# `bash scripts/test.sh --no-sanitize` stops after stage 2; `BUILD_TYPE=Sanitize bash
# scripts/test.sh` runs stage 3 alone.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${BUILD_TYPE:-}" != Sanitize ]; then
  bash "$root/scripts/setup.sh"
  ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
  bash "$root/scripts/fuzz.sh"
  [ "${1:-}" != --no-sanitize ] || exit 0
fi
BUILD_TYPE=Sanitize bash "$root/scripts/setup.sh"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$(nproc)"
