#pragma once
// `stereotoon bake` as one library call (docs/pipeline.md; issue 18 "thin CLI", issue 25):
// plan (plan_bake_jobs.h: outputs named and checked before any work), then every input baked
// one after another, or -j N at once in child processes (core/run_child_processes.h), each
// through the cache when one is given (bake_cache.h), then the report. Outputs are written
// atomically (core/atomic_file.h): .drc first, then .glb; a .drc whose .glb failed is removed.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"
#include "pipeline/bake_settings.h"

namespace st {

// Where a batch talks (the CLI routes these to stderr). Any may be empty.
struct BakeMessages {
  std::function<void(const std::string&)> info, verbose, warn;
  std::function<void(const Status&)> error;
  // A one-line progress display (inputs baked one after another): a label ("[2/5] spot.obj"),
  // the stage and the keyframe (−1: a mesh stage).
  std::function<void(const std::string& label, const std::string& stage, int keyframe)> progress;
  std::function<void()> progress_done;
};

struct BakeBatchResult {
  std::vector<BakeJob> jobs;
  std::vector<int> codes;  // per job: 0 or its exit code (−1: not started after --fail-fast)
  nlohmann::json report;   // {"version", "inputs": [...]}
  int failed = 0;
  // 0 when every job succeeded; the job's code with one input; 3 when any of several failed.
  int exit_code = 0;
};

// Plans, runs and reports. An error Status means nothing was done (planning failed) or the
// report could not be written.
Result<BakeBatchResult> RunBakeBatch(const BakeBatchSettings& settings, const BakeMessages& messages);

}  // namespace st
