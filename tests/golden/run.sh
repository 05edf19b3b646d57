#!/usr/bin/env bash
# Golden images of the default asset (issue 9): bake Spot with its views at 256², then
# `verify --golden` compares the anaglyph of every keyframe with tests/golden/spot_k<K>.png
# (per-channel tolerance 2, at most 0.2% of pixels beyond it) and writes .diff.png/.actual.png
# on failure. Update after an intended change:  scripts/update-golden.sh
#   run.sh BINARY SOURCE_DIR [--update]
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
"$BIN" bake "$SRC/assets/spot.obj" --views "$SRC/assets/spot_views.json" --size 256x256 \
  -o "$WORK/spot.glb" -q
if [ "${3:-}" = "--update" ]; then
  "$BIN" verify "$WORK/spot.glb" --size 256x256 --golden "$SRC/tests/golden" --update-golden
else
  GOLD="$WORK/golden"
  cp -r "$SRC/tests/golden" "$GOLD"
  if ! "$BIN" verify "$WORK/spot.glb" --size 256x256 --golden "$GOLD"; then
    mkdir -p "${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}"
    cp "$GOLD"/*.diff.png "$GOLD"/*.actual.png "${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}/" 2>/dev/null || true
    echo "golden mismatch: diff images in ${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}"
    exit 1
  fi
fi
