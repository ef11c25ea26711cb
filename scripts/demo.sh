#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job on its built-in default.
# The main job (percept demo on the simulated camera network) is not built yet; until it is,
# this prints what the build is and what it finds (percept info).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
exec ./build/bin/percept info
