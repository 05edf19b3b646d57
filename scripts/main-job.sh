#!/usr/bin/env bash
# The main job on the default asset, with an already built binary:
#   scripts/main-job.sh BINARY OUT_DIR [MESH [VIEWS]]
# Called by scripts/run-main.sh (README command 1) and by the end-to-end test, so both
# exercise exactly the same steps: inspect → bake (.glb + .drc + report) → render the stereo
# image (anaglyph, side by side, and a before/after pair) → verify.
set -euo pipefail
BIN=$1
OUT=$2
HERE="$(cd "$(dirname "$0")/.." && pwd)"
MESH=${3:-$HERE/assets/spot.obj}
VIEWS=${4:-$HERE/assets/spot_views.json}
mkdir -p "$OUT"
NAME=$(basename "${MESH%.*}")

echo "== inspect $MESH"
"$BIN" inspect "$MESH" --json > "$OUT/inspect.json"
echo "== bake -> $OUT/$NAME.glb, $OUT/$NAME.drc, $OUT/${NAME}_report.json"
"$BIN" bake "$MESH" --views "$VIEWS" -o "$OUT/$NAME.glb" --drc "$OUT/$NAME.drc" \
  --report "$OUT/${NAME}_report.json" -v
echo "== render -> $OUT/${NAME}_anaglyph.png, ${NAME}_sbs.png, ${NAME}_before.png, ${NAME}_after.png"
"$BIN" render "$OUT/$NAME.glb" -o "$OUT/${NAME}_anaglyph.png" --mode anaglyph
"$BIN" render "$OUT/$NAME.glb" -o "$OUT/${NAME}_sbs.png" --mode sbs --size 768x768
"$BIN" render "$OUT/$NAME.glb" -o "$OUT/${NAME}_before.png" --mode left --light initial --no-offsets --size 768x768
"$BIN" render "$OUT/$NAME.glb" -o "$OUT/${NAME}_after.png" --mode left --size 768x768
# Between keyframes the baked (view-dependent) lines belong to another view: draw the
# runtime ridges and contours of the interpolated view instead (docs/rendering.md).
"$BIN" render "$OUT/$NAME.glb" -o "$OUT/${NAME}_t05.png" --time 0.5 --size 768x768 --lines runtime
echo "== verify"
"$BIN" verify "$OUT/$NAME.glb" --report "$OUT/${NAME}_verify.json"
# glTF in, glTF out (issue 21): the textured Spot, its material kept, albedo in the toon rule;
# README's textured before/after pictures are these two renders.
TEXTURED="$HERE/../shared/assets/textured/spot_textured.glb"
if [ "$NAME" = spot ] && [ -f "$TEXTURED" ]; then
  echo "== textured glTF -> $OUT/spot_textured.glb, spot_textured_before.png, spot_textured_after.png"
  "$BIN" bake "$TEXTURED" --views "$VIEWS" -o "$OUT/spot_textured.glb" --report "$OUT/spot_textured_report.json" -q
  "$BIN" render "$OUT/spot_textured.glb" -o "$OUT/spot_textured_before.png" --mode left --light initial --no-offsets --size 768x768
  "$BIN" render "$OUT/spot_textured.glb" -o "$OUT/spot_textured_after.png" --mode left --size 768x768
fi
if [ "$NAME" = spot ]; then
  # README's figures come from this bake (scripts/readme-figures.py --splice README.md).
  python3 "$HERE/scripts/readme-figures.py" "$OUT" --write "$OUT/readme_figures.md"
  echo "== README figures -> $OUT/readme_figures.md"
fi
echo "== done: outputs in $OUT"
