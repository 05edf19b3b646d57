#!/usr/bin/env bash
# Fresh clone → first .glb (issue 20, the "first use" row of docs/benchmarks.md "Bake budget"):
# clones the committed HEAD of this checkout into a temporary folder under /tmp, builds what
# README command 1 builds (scripts/run-main.sh: scripts/build.sh with TARGETS=stereotoon and
# UNITY=1) without ccache, then bakes the default asset as the main job does
# (scripts/main-job.sh's bake step). Dependencies must already be installed: install time is
# not part of the figure.
#   scripts/first-use.sh [JOBS]        (default JOBS=2; UNITY=0 in the environment: file by file)
# Prints one line of key=value pairs on stdout (seconds, wall; build_cpu_s: the build's user +
# system CPU time, less sensitive to a loaded machine than its wall time):
#   first_use_s=… clone_s=… build_s=… build_cpu_s=… bake_s=… compile_steps=… unity=…
#   load_before=… load_after=…
# and removes the clone. Exit status 0 only when the .glb was written.
set -euo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
JOBS=${1:-2}
TMP=$(mktemp -d /tmp/stereotoon-first-use.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
now() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
LOAD0=$(load)
T0=$(now)
git clone -q --no-hardlinks "$HERE" "$TMP/src"
T1=$(now)
UNITY=${UNITY:-1}
# CCACHE=0: build.sh sets no launcher; CCACHE_DISABLE=1 in case a compiler wrapper would.
cpu() { awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat; }  # this script + its waited-for children, ticks
C1=$(cpu)
(cd "$TMP/src" && CCACHE=0 CCACHE_DISABLE=1 BUILD_DIR=build JOBS=$JOBS TARGETS=stereotoon UNITY=$UNITY \
   bash scripts/build.sh >"$TMP/build.log" 2>&1) || { tail -40 "$TMP/build.log" >&2; exit 1; }
C2=$(cpu)
T2=$(now)
STEPS=$(grep -c '^\[' "$TMP/build.log" || true)
"$TMP/src/build/tools/stereotoon" bake "$TMP/src/assets/spot.obj" \
  --views "$TMP/src/assets/spot_views.json" -o "$TMP/spot.glb" --drc "$TMP/spot.drc" \
  --report "$TMP/spot_report.json" -q
T3=$(now)
test -s "$TMP/spot.glb"
awk -v t0="$T0" -v t1="$T1" -v t2="$T2" -v t3="$T3" -v n="$STEPS" -v l0="$LOAD0" -v l1="$(load)" \
  -v c="$((C2 - C1))" -v hz="$(getconf CLK_TCK)" -v u="$UNITY" \
  'BEGIN { printf "first_use_s=%.1f clone_s=%.1f build_s=%.1f build_cpu_s=%.1f bake_s=%.1f compile_steps=%d unity=%s load_before=%s load_after=%s\n",
           t3 - t0, t1 - t0, t2 - t1, c / hz, t3 - t2, n, u, l0, l1 }'
