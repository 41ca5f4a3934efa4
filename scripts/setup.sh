#!/usr/bin/env bash
# Installs the Debian packages Dyson needs (only those missing), then configures and builds it
# (CMake, Ninja, Release unless BUILD_TYPE says otherwise) in ./build; BUILD_TYPE=Sanitize
# (AddressSanitizer + UBSan, no benchmarks) builds in ./build-sanitize instead. MuJoCo is for the tests
# and benchmarks only (a second engine to check the dynamics against); Graphviz draws
# `dyson graph`; gnuplot the quick start's plot; Chromium and ffmpeg render `dyson movie` (and
# run the viewer's browser tests); Node.js bundles the viewer from viewer/package-lock.json;
# clang 14 and its libFuzzer build the fuzz targets (scripts/fuzz.sh); LLVM 14 is the in-process
# JIT's (compiler/jit/); Open MPI runs `dyson sweep` across ranks (docs/sweeps.md); dpkg-dev
# (dpkg-shlibdeps) and file are what `cpack -G DEB` reads the libraries' dependencies with.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libboost1.74-dev liburdfdom-dev libtinyxml2-dev libsundials-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev
  gnuplot-nox graphviz
  chromium ffmpeg
  clang-14 libclang-rt-14-dev llvm-14-dev
  libopenmpi-dev openmpi-bin
  dpkg-dev file
  ccache
)
# Node.js and npm: the machine's own if it has them (a newer Node.js than Debian's), else Debian's.
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's npm packages, exactly as the committed lock file says; again only when it changed.
lock_sum=$(sha256sum "$root/viewer/package-lock.json" | cut -d' ' -f1)
if [ "$(cat "$root/viewer/node_modules/.dyson-lock-sha256" 2>/dev/null)" != "$lock_sum" ]; then
  echo "setup: npm ci (viewer/)"
  (cd "$root/viewer" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$lock_sum" > "$root/viewer/node_modules/.dyson-lock-sha256"
fi

build_dir="$root/build"
extra=()
if [ "${BUILD_TYPE:-}" = Sanitize ]; then
  build_dir="$root/build-sanitize"
  extra=(-DDYSON_BUILD_BENCHMARKS=OFF)
fi
# ccache: a second set-up rebuilds only what changed (its cache is ~/.cache/ccache).
if command -v ccache >/dev/null; then
  extra+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "${extra[@]}"
cmake --build "$build_dir" -j "$(nproc)"
