#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan + UBSan and runs each one for a bounded time
# over its committed corpus (fuzz/corpus/<target>/) plus seeds from tests/data.
#   scripts/fuzz.sh [SECONDS_PER_TARGET]     (default ${FUZZ_SECONDS:-30})
# Any crash, leak, timeout or UBSan report fails (exit 1); reproducers are left in
# ${BUILD_DIR:-build-fuzz}/finds/. New interesting inputs are NOT written back into the
# committed corpus (run with FUZZ_MERGE=1 to merge them in).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER=${1:-${FUZZ_SECONDS:-30}}
B=${BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSTEREOTOON_FUZZ=ON >/dev/null
cmake --build "$B" -j "${JOBS:-$(nproc)}"
mkdir -p "$B/finds"
seeds_for() {
  case "$1" in
    obj|ply|off|stl) find tests/data -type f -iname "*.$1" ;;
    views) find tests/data -type f -iname "*.json" ;;
    baked) find tests/data fuzz/corpus/baked -type f \( -iname "*.glb" -o -iname "*.drc" \) 2>/dev/null ;;
    gltf) find tests/data -type f \( -iname "*.glb" -o -iname "*.gltf" \) 2>/dev/null ;;
  esac
}
total=0
status=0
for t in obj ply off stl views baked gltf; do
  corpus="fuzz/corpus/$t"
  mkdir -p "$corpus"
  work="$B/corpus-$t"
  rm -rf "$work"
  mkdir -p "$work"
  cp "$corpus"/* "$work"/ 2>/dev/null || true
  # Seeds up to 64 KiB: libFuzzer's length limit starts at the largest input, so one large seed
  # (the textured Spot's 512 KB OBJ) made every generated input that long and the target run a
  # tenth of the others' executions; small files cover the same parser paths.
  while IFS= read -r f; do
    if [ "$(stat -c %s "$f")" -le 65536 ]; then cp "$f" "$work/seed_$(basename "$f")"; fi
  done < <(seeds_for "$t")
  log="$B/fuzz_$t.log"
  if ! "$B/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER" -timeout=10 -rss_limit_mb=2048 \
       -max_len=1048576 -artifact_prefix="$B/finds/$t-" -print_final_stats=1 "$work" >"$log" 2>&1; then
    echo "fuzz_$t: FAILED (see $log and $B/finds/)"
    tail -30 "$log"
    status=1
  fi
  runs=$(grep -E "^stat::number_of_executed_units" "$log" | awk '{print $2}' | tail -1)
  runs=${runs:-0}
  total=$((total + runs))
  echo "fuzz_$t: $runs executions in ${SECONDS_PER}s, corpus $(ls "$work" | wc -l) inputs"
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    "$B/fuzz/fuzz_$t" -merge=1 "$corpus" "$work" >/dev/null 2>&1 || true
  fi
done
echo "fuzz: $total executions in total"
exit $status
