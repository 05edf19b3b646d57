#!/usr/bin/env bash
# Bench row of docs/benchmarks.md "Cooking with Bazel" (issue 24): the shared meshes cooked
#   1. by `stereotoon bake MESHES --out-dir D -j 2` (the tool's own scheduler),
#   2. by Bazel with an empty cache (machine 1: fresh output base, --disk_cache empty),
#   3. by Bazel on "machine 2" (another fresh output base and workspace copy) with that cache,
#   4. a no-op rebuild on machine 2.
# Wall times of the build commands (the Bazel server is started before, its start-up is
# reported on its own), bake actions executed, and whether Bazel's .glb equal the tool's.
#   scripts/bench-bazel.sh [BINARY [MESH_DIR]]   (defaults: build/tools/stereotoon,
#   ../shared/assets/meshes). Options as the tool's defaults (1024², default view).
set -euo pipefail
HERE=$(cd "$(dirname "$0")/.." && pwd)
BIN=$(readlink -f "${1:-$HERE/build/tools/stereotoon}")
MESHES=$(cd "${2:-$HERE/../shared/assets/meshes}" && pwd)
W=$(mktemp -d "${TMPDIR:-/tmp}/stereotoon-bench-bazel.XXXXXX")
cleanup() {
  for m in 1 2; do
    if [ -e "$W/ob$m/server" ]; then (cd "$W/ws$m" && bazel --output_base="$W/ob$m" shutdown) || true; fi
  done
  chmod -R u+w "$W" 2>/dev/null || true
  rm -rf "$W"
}
trap cleanup EXIT
now() { date +%s.%N; }
secs() { python3 -c "print('%.1f' % ($2 - $1))"; }

cp -a "$HERE/bazel" "$W/bazel"
for m in 1 2; do
  mkdir -p "$W/ws$m/assets/models"
  cp "$MESHES"/*.obj "$W/ws$m/assets/models/"
  cat > "$W/ws$m/WORKSPACE" <<'EOF'
local_repository(name = "stereotoon_rules", path = "../bazel")
load("@stereotoon_rules//:repositories.bzl", "stereotoon_tool")
stereotoon_tool(name = "stereotoon")
EOF
  cat > "$W/ws$m/assets/BUILD.bazel" <<'EOF'
load("@stereotoon_rules//:defs.bzl", "stereotoon_bake_folder")
stereotoon_bake_folder(name = "models", srcs = glob(["models/*.obj"]), report = False, quiet = True)
EOF
  cp "$HERE/tests/bazel/example/.bazelrc" "$W/ws$m/.bazelrc"
done
N=$(ls "$MESHES"/*.obj | wc -l)
bz() { local m=$1; shift; (cd "$W/ws$m" && STEREOTOON_BIN="$BIN" bazel --output_base="$W/ob$m" --max_idle_secs=300 "$@"); }
count() { python3 "$HERE/tests/bazel/bazel_log.py" summary "$1" | cut -d" " -f1-2; }  # executed hits
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"

t=$(now); "$BIN" bake "$MESHES"/*.obj --out-dir "$W/local" -j 2 -q; LOCAL=$(secs "$t" "$(now)")
echo "bake -j 2: $LOCAL s, $N inputs"

t=$(now); bz 1 info release >/dev/null 2>&1; START1=$(secs "$t" "$(now)")
t=$(now); bz 2 info release >/dev/null 2>&1; START2=$(secs "$t" "$(now)")
FLAGS=(--disk_cache="$W/cache" --jobs=2 --color=no --curses=no)
t=$(now); bz 1 build //assets:models "${FLAGS[@]}" --execution_log_json_file="$W/cold.json" > "$W/cold.log" 2>&1
COLD=$(secs "$t" "$(now)"); read -r COLD_EX COLD_HIT < <(count "$W/cold.json")
echo "bazel cold: $COLD s, $COLD_EX executed, $COLD_HIT cache hits (server start $START1 s)"
t=$(now); bz 2 build //assets:models "${FLAGS[@]}" --execution_log_json_file="$W/warm.json" > "$W/warm.log" 2>&1
WARM=$(secs "$t" "$(now)"); read -r WARM_EX WARM_HIT < <(count "$W/warm.json")
echo "bazel warm (other output base): $WARM s, $WARM_EX executed, $WARM_HIT cache hits (server start $START2 s)"
t=$(now); bz 2 build //assets:models "${FLAGS[@]}" > "$W/noop.log" 2>&1; NOOP=$(secs "$t" "$(now)")
echo "bazel no-op rebuild: $NOOP s"
SAME=yes
for f in "$W/local"/*.glb; do
  cmp -s "$f" "$W/ws1/bazel-bin/assets/models/$(basename "$f")" || SAME=no
done
echo "Bazel .glb == bake -j 2 .glb: $SAME"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| $N shared meshes | $LOCAL s | $COLD s ($COLD_EX executed) | $WARM s ($WARM_EX executed, $WARM_HIT hits) | $NOOP s | $START1 / $START2 s | $SAME |"
