#!/usr/bin/env bash
# Regenerates tests/golden/*.png from the current build (after an intended rendering change;
# look at the images before committing them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/golden/run.sh "$PWD/${BUILD_DIR:-build}/tools/stereotoon" "$PWD" --update
