#!/usr/bin/env bash
# The pose benchmark and its reference in one run: bench_pose (percept, OpenCV DNN) and the
# same PoseNet model under TF.js's pure-JS CPU backend on the same machine.
# Usage: bench/pose/run.sh [build dir]   (needs -DPERCEPT_BUILD_BENCH=ON and scripts/fetch-models.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
"$build/bench/bench_pose" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
echo
echo "TF.js reference (tools/tfjs-reference, pure-JS CPU backend), PoseNet 385x385:"
(cd tools/tfjs-reference && { [ -d node_modules/@tensorflow/tfjs ] || npm ci --silent --no-audit --no-fund; })
node tools/tfjs-reference/reference.js time models/human-models/posenet.json 5 2>/dev/null | grep '^{'
echo "TF.js reference, MoveNet MultiPose 256x256 with its own decoding graph:"
node tools/tfjs-reference/reference.js time models/human-models/movenet-multipose.json 5 2>/dev/null | grep '^{'
