#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job on its built-in default:
# percept demo, multi-view multi-person 3D pose tracking on the simulated office-4cam network
# (4 asynchronous Kinect v2, 3 people, 60 s) with the oracle 2D estimator. Outputs in out/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/fetch-models.sh
bash scripts/fetch-web.sh
bash scripts/build.sh
./build/bin/percept info
./build/bin/percept demo --out out/demo "$@"
echo "demo: tracks.jsonl, metrics.json, top_view.png and snapshots.png are in out/demo"
