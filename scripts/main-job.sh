#!/usr/bin/env bash
# The main job on the default asset, with an already built binary:
#   scripts/main-job.sh BINARY OUT_DIR [MESH]
# Called by scripts/run-main.sh (README command 1) and by the end-to-end test, so both
# exercise exactly the same steps. Each step grows as the pipeline's issues land.
set -euo pipefail
BIN=$1
OUT=$2
HERE="$(cd "$(dirname "$0")/.." && pwd)"
MESH=${3:-$HERE/assets/spot.obj}
mkdir -p "$OUT"
# Commands appear as their stages land.
has_cmd() { "$BIN" --help | grep -qE "^  $1 "; }

echo "== inspect $MESH"
"$BIN" inspect "$MESH"
"$BIN" inspect --json "$MESH" > "$OUT/inspect.json"

if has_cmd curvature; then
  echo "== curvature -> $OUT/curvature.csv"
  "$BIN" curvature "$MESH" --csv "$OUT/curvature.csv"
fi
if has_cmd segments; then
  echo "== segments -> $OUT/segments/"
  "$BIN" segments "$MESH" --out-dir "$OUT/segments"
fi
if has_cmd light; then
  echo "== light"
  "$BIN" light "$MESH" --report "$OUT/light.json"
fi
echo "== done: outputs in $OUT"
