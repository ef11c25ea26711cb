#!/usr/bin/env bash
# The sanitizer subset of CI (.ci/run; docs/reliability.md): percept's core, io and nn libraries
# (the readers of images, clouds, calibration, recordings, YAML and TF.js models) and their unit
# tests, built with AddressSanitizer + UndefinedBehaviorSanitizer (GCC, -O1) in build-asan/ and
# run with every report fatal. Leaks inside third-party libraries
# are suppressed by tests/sanitizers/lsan.supp. Needs scripts/setup.sh's packages.
# Extra arguments go to each test binary, e.g. scripts/sanitize.sh --gtest_filter='Pcd*'
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${PERCEPT_ASAN_BUILD_DIR:-build-asan}
if [ ! -f "$dir/build.ninja" ]; then
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Asan -DCMAKE_CXX_FLAGS_ASAN="-O1 -g1" -DCMAKE_C_FLAGS_ASAN="-O1 -g1" \
    -DPERCEPT_SANITIZE=ON -DPERCEPT_WITH_CUDA=OFF -DPERCEPT_BUILD_BENCH=OFF >"$dir.configure.log" 2>&1 \
    || { cat "$dir.configure.log" >&2; echo "sanitize: cmake configure failed" >&2; exit 1; }
fi
cmake --build "$dir" -j "$(nproc)" --target test_core test_io test_nn
export ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers/lsan.supp
for t in core io nn; do
  echo "sanitize: test_$t under ASan + UBSan"
  "$dir/tests/$t/test_$t" --gtest_brief=1 "$@"
done
echo "sanitize: no sanitizer report"
