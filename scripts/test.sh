#!/usr/bin/env bash
# The test suite. Exits non-zero on the first stage that fails.
#   bash scripts/test.sh          set up and build Dyson (Release, build/) and run the whole suite
#                                 there with CTest: GoogleTest, the end-to-end runs, the viewer in
#                                 headless Chromium, the fuzz corpora replayed (README: about 12
#                                 minutes from a clean clone on 2 cores, the suite about 3).
#   bash scripts/test.sh --full   the same, then a short run of each libFuzzer target
#                                 (scripts/fuzz.sh: clang, build-fuzz/) and the suite again under
#                                 AddressSanitizer + UndefinedBehaviorSanitizer (build-sanitize/,
#                                 where the long learning tests run in their short form). CI runs
#                                 this one (.ci/run).
#   bash scripts/test.sh --sanitize   only the sanitizer stage.
# Extra arguments after `--` go to every ctest call (e.g. `-- -R Hopper` or `-- -L fuzz`).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
stages=(release)
ctest_arguments=()
while [ $# -gt 0 ]; do
  case "$1" in
    --full) stages=(release fuzz sanitize) ;;
    --sanitize) stages=(sanitize) ;;
    --) shift; ctest_arguments=("$@"); break ;;
    *) echo "usage: scripts/test.sh [--full | --sanitize] [-- CTEST_ARGUMENTS...]" >&2; exit 2 ;;
  esac
  shift
done
# Before issue 26 the sanitizer stage alone was BUILD_TYPE=Sanitize bash scripts/test.sh.
[ "${BUILD_TYPE:-}" != Sanitize ] || stages=(sanitize)

# Each stage prints how long it took, so a slow stage is seen in CI's log.
timed() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "test.sh: $name took $((SECONDS - start)) s"
}

for stage in "${stages[@]}"; do
  case "$stage" in
    release)
      timed "set-up and build (Release)" bash "$root/scripts/setup.sh"
      timed "the suite (Release)" \
        ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)" "${ctest_arguments[@]}"
      ;;
    fuzz)
      timed "the libFuzzer runs" bash "$root/scripts/fuzz.sh"
      ;;
    sanitize)
      timed "set-up and build (Sanitize)" env BUILD_TYPE=Sanitize bash "$root/scripts/setup.sh"
      export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
      export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
      timed "the suite (Sanitize)" \
        ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$(nproc)" \
        "${ctest_arguments[@]}"
      ;;
  esac
done
