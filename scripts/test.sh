#!/usr/bin/env bash
# Sets up and builds Dyson, then runs the whole test suite (CTest + GoogleTest).
# Exits non-zero on any failure. Then a short run of each fuzz target (scripts/fuzz.sh, built
# with clang in build-fuzz/). BUILD_TYPE=Sanitize runs the suite under AddressSanitizer and
# UndefinedBehaviorSanitizer instead, built in build-sanitize/ (scripts/setup.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
build_dir="$root/build"
if [ "${BUILD_TYPE:-}" = Sanitize ]; then
  build_dir="$root/build-sanitize"
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
[ "${BUILD_TYPE:-}" = Sanitize ] || "$root/scripts/fuzz.sh"
