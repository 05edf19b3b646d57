#!/usr/bin/env bash
# Golden images of the default asset (issue 9) and of the textured Spot glTF (issue 21): bake
# each with Spot's views at 256², then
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
# The textured Spot (issue 21): the enriched glTF keeps its material, and verify draws the albedo.
"$BIN" bake "$SRC/tests/data/textured/spot_textured.glb" --views "$SRC/assets/spot_views.json" \
  --size 256x256 -o "$WORK/spot_textured.glb" -q
if [ "${3:-}" = "--update" ]; then
  for f in spot spot_textured; do
    "$BIN" verify "$WORK/$f.glb" --size 256x256 --golden "$SRC/tests/golden" --update-golden
  done
else
  GOLD="$WORK/golden"
  cp -r "$SRC/tests/golden" "$GOLD"
  if ! "$BIN" verify "$WORK/spot.glb" --size 256x256 --golden "$GOLD" ||
     ! "$BIN" verify "$WORK/spot_textured.glb" --size 256x256 --golden "$GOLD"; then
    mkdir -p "${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}"
    cp "$GOLD"/*.diff.png "$GOLD"/*.actual.png "${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}/" 2>/dev/null || true
    echo "golden mismatch: diff images in ${GOLDEN_FAILURES:-/tmp/stereotoon-golden-failures}"
    exit 1
  fi
fi
