#!/usr/bin/env bash
# Regenerates the expectations (// CHECK: and // expect ...: lines) of the golden tests from the
# compiler's current output. Review the diff (git diff tests/compiler/golden) like code.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cmake --build "$root/build" --target compiler_tests
DYSON_UPDATE_GOLDEN=1 "$root/build/tests/compiler/compiler_tests" --gtest_filter='Golden/*' \
  "$@" | grep -E "updated|FAILED" || true
