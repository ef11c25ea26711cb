#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job on its built-in default.
# The main job (percept demo: multi-view 3D pose tracking on the simulated camera network) is
# not built yet. Until it is, this shows what exists: the build (percept info), and 5 s of the
# simulated office-4cam network written as a recording with ground truth, then inspected.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/fetch-models.sh
bash scripts/build.sh
./build/bin/percept info
./build/bin/percept sim --scenario office-4cam --duration 5 --out out/office-4cam --overwrite
./build/bin/percept recording inspect out/office-4cam
./build/bin/percept sim --scenario office-4cam --preview out/office-4cam-preview --at 4
echo "demo: the recording is in out/office-4cam, pictures of one frame per camera in out/office-4cam-preview"
