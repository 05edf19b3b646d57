#!/usr/bin/env bash
# README command 1: installs what is missing, builds, and runs the main job on the
# embedded default asset (assets/spot.obj). Outputs go to ${OUT_DIR:-out}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# Only what the main job runs (the stereotoon target: no tests, benchmarks or CGAL cross-check;
# command 2, scripts/test.sh, builds those), as a unity build (UNITY=1, scripts/build.sh):
# the stage libraries and the CLI in batches of 8 sources, about half the compile time of a
# file-by-file build (docs/benchmarks.md "First use"). UNITY=0 builds file by file.
TARGETS=${TARGETS:-stereotoon} UNITY=${UNITY:-1} bash scripts/build.sh
bash scripts/main-job.sh "$PWD/${BUILD_DIR:-build}/tools/stereotoon" "${OUT_DIR:-out}"
