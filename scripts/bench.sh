#!/usr/bin/env bash
# Reruns every benchmark (bench/bench_*.cpp, Google Benchmark) and writes Google Benchmark
# JSON per program to ${OUT:-bench-results}/. The figures in docs/benchmarks.md were taken
# with these programs; rerun on an idle machine (no parallel builds) before comparing.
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
