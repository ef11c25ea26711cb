#!/usr/bin/env bash
# The README's second command: set up, build, and run every test (CTest, default labels).
# Extra arguments go to ctest, e.g. scripts/test.sh -R Recording
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/fetch-models.sh
bash scripts/fetch-web.sh
bash scripts/fetch-calib-images.sh
bash scripts/build.sh
cd "${PERCEPT_BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)" -LE long "$@"
