#!/usr/bin/env bash
# Reruns every benchmark program (bench/bench_*.cpp, Google Benchmark) with all its cases and
# writes Google Benchmark JSON per program to ${OUT:-bench-results}/. The tables in
# docs/benchmarks.md come from scripts/bench-suite.py, which runs a chosen subset of these
# programs plus the CLI; this script is for digging into one program (pass a filter).
#   scripts/bench.sh [benchmark-filter]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-bench
bash scripts/build.sh
OUT=${OUT:-bench-results}
mkdir -p "$OUT"
for b in "${BUILD_DIR:-build}"/bench/bench_*; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_filter="${1:-.}" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
       --benchmark_out="$OUT/$name.json" --benchmark_out_format=json
done
echo "results in $OUT/"
