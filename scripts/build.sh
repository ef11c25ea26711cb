#!/usr/bin/env bash
# Configures and builds percept in build/ (Release, Ninja, ccache when present).
# Extra arguments go to cmake's configure step, e.g. scripts/build.sh -DPERCEPT_WITH_CUDA=OFF
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PERCEPT_BUILD_DIR:-build}
if [ ! -f "$build_dir/build.ninja" ] || [ $# -gt 0 ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >"$build_dir.configure.log" 2>&1 \
    || { cat "$build_dir.configure.log" >&2; echo "build: cmake configure failed" >&2; exit 1; }
fi
cmake --build "$build_dir" -j "$(nproc)"
