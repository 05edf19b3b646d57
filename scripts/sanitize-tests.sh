#!/usr/bin/env bash
# AddressSanitizer + UBSan build of a representative subset of the test suite (issue 11;
# docs/robustness.md "Sanitizers"). Configures ${ASAN_BUILD_DIR:-build-asan} with
# -DSTEREOTOON_SANITIZE=ON (gcc, -O1, line tables, asserts on), builds the binary and the
# subset's test programs, and runs them with halt_on_error: any ASan or UBSan report, or a
# leak, fails (exit 1). scripts/test.sh calls it (SANITIZE=0 skips it there).
#   scripts/sanitize-tests.sh            the subset below
#   SANITIZE_FILTER_<test>=... overrides one program's gtest filter (e.g. to run all of it)
#
# The subset (chosen for coverage per CI second; docs/robustness.md lists the timings). To
# keep the build inside its CI budget only the readers' side is built: the stages and
# commands of the analysis pipeline are left out (STEREOTOON_SKIP_STAGES/_COMMANDS), so the
# binary has `inspect` and `curvature`; corpus lines for other commands are skipped here
# (they run in the Release suite).
#   test_mesh         every reader, bad-file corpus, stats, repair
#   test_view         views files (parser errors, every bad views file in-process), cameras
#   test_bake         .glb/.drc write + read round trips, damaged and lying files
#   test_robustness   the bad-input corpus through the ASan binary (inspect), budgets, Draco
#                     pre-parse
#   test_e2e          CLI error paths (usage, missing and unknown inputs)
#   test_curvature    curvature on analytic surfaces, Loop subdivision, CSV contract, errors
set -euo pipefail
cd "$(dirname "$0")/.."
main() {
B=${ASAN_BUILD_DIR:-build-asan}
TESTS=(test_mesh test_view test_bake test_robustness test_e2e test_curvature)
declare -A FILTER=(
  [test_mesh]='*'
  [test_view]='*'
  [test_bake]='BakeFormat.*'
  [test_robustness]='*'
  [test_e2e]='Cli.*'
  [test_curvature]='Curvature.*:SubdivideLoop.*:CurvatureCli.Errors:CurvatureCli.CsvContract*'
)
SKIP_STAGES="gl;gbuffer;segment;depth;toon;light;shading;lines;pipeline;render"
SKIP_COMMANDS="bake;compare;light;lines;render;ridges;segments;verify;view"
start=$(date +%s)
# -O1: ASan's recommended level (fast enough, keeps frames); -g1: line tables for reports.
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSTEREOTOON_SANITIZE=ON -DSTEREOTOON_BUILD_BENCHMARKS=OFF \
  -DSTEREOTOON_SKIP_STAGES="$SKIP_STAGES" -DSTEREOTOON_SKIP_COMMANDS="$SKIP_COMMANDS" >/dev/null
cmake --build "$B" -j "${JOBS:-$(nproc)}" --target stereotoon "${TESTS[@]}"
built=$(date +%s)

# halt_on_error everywhere; leaks are errors (suppressions, by third-party library name
# only: tests/robustness/lsan.supp).
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/robustness/lsan.supp:print_suppressions=0}
status=0
for t in "${TESTS[@]}"; do
  var="SANITIZE_FILTER_$t"
  filter=${!var:-${FILTER[$t]}}
  bin=$(find "$B/tests" -type f -name "$t" -perm -u+x | head -1)
  t0=$(date +%s)
  if ! "$bin" --gtest_filter="$filter" --gtest_brief=1 > "$B/$t.log" 2>&1; then
    echo "sanitize: $t FAILED (see $B/$t.log)"
    grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:|FAILED" "$B/$t.log" | head -20 || true
    status=1
  fi
  echo "sanitize: $t ($filter): $(grep -Eo '[0-9]+ tests? from [0-9]+ test suites? ran' "$B/$t.log" | tail -1), $(( $(date +%s) - t0 )) s"
done
echo "sanitize: build $(( built - start )) s, tests $(( $(date +%s) - built )) s"
return $status
}
# (A function: bash reads it whole, so editing this file during a run cannot break the run.)
main "$@"
