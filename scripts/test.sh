#!/usr/bin/env bash
# README command 2 (and what .ci/run calls): installs what is missing, builds, runs every
# test through CTest. Needs ../shared/assets/meshes beside the checkout (or
# STEREOTOON_SHARED_MESHES pointing at it) for the real-mesh tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/install-npm.sh
bash scripts/build.sh
# The unity configuration of README command 1 (scripts/check-unity.sh: its batches through the
# compiler's front end, -Werror): a file-local name clash between two files of one batch fails
# here, not on a user's first build. UNITY_CHECK=0 skips it.
if [ "${UNITY_CHECK:-1}" != 0 ]; then bash scripts/check-unity.sh; fi
# Fuzz smoke run of every reader under ASan+UBSan (scripts/fuzz.sh; docs/robustness.md),
# before the unit tests so that CTest's summary is the last thing printed.
FUZZ_SECONDS=${FUZZ_SECONDS:-15} bash scripts/fuzz.sh
# ASan + UBSan build of a representative subset of the tests (scripts/sanitize-tests.sh;
# docs/robustness.md "Sanitizers"). SANITIZE=0 skips it.
if [ "${SANITIZE:-1}" != 0 ]; then bash scripts/sanitize-tests.sh; fi
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 900
