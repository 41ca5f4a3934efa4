#!/usr/bin/env bash
# Builds Dyson's libFuzzer targets (tests/fuzz/: clang 14, ASan + UBSan + libFuzzer) in
# build-fuzz/, then runs them:
#   bash scripts/fuzz.sh                   # CTest's short run of every target (DYSON_FUZZ_SECONDS
#                                          #   each, 20 by default), as scripts/test.sh does
#   bash scripts/fuzz.sh TARGET SECONDS    # a campaign: one target (dnd_text, urdf, ...) for
#                                          #   SECONDS; new inputs in build-fuzz/tests/fuzz/corpus/
#   bash scripts/fuzz.sh --merge TARGET    # minimizes the committed corpus with what campaigns found
# A crash, a hang (5 s), a leak or more than 2 GiB stops the target; the input that did it is in
# build-fuzz/tests/fuzz/artifacts/TARGET/ (tests/fuzz/README.md: what to do with it).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$root/build-fuzz"
fuzz_dir="$build_dir/tests/fuzz"

# scripts/setup.sh installs clang 14 and libFuzzer with the rest, the first time.
for package in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    { bash "$root/scripts/setup.sh"; break; }
done
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=Sanitize -DDYSON_FUZZ=ON -DDYSON_BUILD_BENCHMARKS=OFF "${launcher[@]}" \
  -DDYSON_FUZZ_SECONDS="${DYSON_FUZZ_SECONDS:-20}" >/dev/null
cmake --build "$build_dir" --target dyson_fuzzers -j "$(nproc)"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
case "${1:-}" in
  "")
    ctest --test-dir "$build_dir" -L fuzz --output-on-failure -j "$(nproc)"
    ;;
  --merge)
    target=${2:?usage: scripts/fuzz.sh --merge TARGET}
    committed="$root/tests/fuzz/corpus/$target"
    merged=$(mktemp -d)
    "$fuzz_dir/fuzz_$target" -merge=1 -timeout=5 "$merged" "$committed" "$fuzz_dir/corpus/$target"
    # Inputs kept for what they once broke (found-*) stay whatever the merge thinks of them.
    find "$committed" -type f ! -name 'found-*' -delete
    cp -n "$merged"/* "$committed"/ 2>/dev/null || true
    rm -rf "$merged"
    echo "fuzz: $(find "$committed" -type f | wc -l) inputs in tests/fuzz/corpus/$target"
    ;;
  *)
    target=$1
    seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
    mkdir -p "$fuzz_dir/corpus/$target" "$fuzz_dir/artifacts/$target"
    "$fuzz_dir/fuzz_$target" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$fuzz_dir/artifacts/$target/" \
      "$fuzz_dir/corpus/$target" "$root/tests/fuzz/corpus/$target"
    ;;
esac
