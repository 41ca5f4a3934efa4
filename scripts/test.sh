#!/usr/bin/env bash
# Sets up and builds Dyson, then runs the whole test suite (CTest + GoogleTest).
# Exits non-zero on any failure.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
