#pragma once
// What `stereotoon bake` is asked to do, as plain data (docs/pipeline.md): the CLI parses its
// command line into BakeBatchSettings (tools/cmd_bake.cpp) and calls RunBakeBatch
// (bake_batch.h); PlanBakeJobs (plan_bake_jobs.h) turns it into one BakeJob per input.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bake/write_baked.h"
#include "pipeline/analyze_mesh.h"

namespace st {

struct BakeBatchSettings {
  std::vector<std::filesystem::path> inputs;  // mesh files, or folders (their meshes, by name)
  std::filesystem::path output;               // -o: the .glb of a single input
  std::filesystem::path drc;                  // --drc: its .drc
  std::filesystem::path out_dir;              // --out-dir: DIR/<stem>.glb per input
  bool write_drc = false;                     // with out_dir: DIR/<stem>.drc too
  bool keep_tree = false;                     // with out_dir: mirror the input folders
  std::filesystem::path views;                // empty: the default keyframe
  std::filesystem::path report;               // the bake report (JSON)
  std::filesystem::path depfile;              // Makefile depfile (single input)
  std::filesystem::path cache;                // cache folder (bake_cache.h); empty: none
  std::uint64_t cache_max_bytes = 0;          // LRU cap of the cache; 0: none
  int jobs = 1;                               // inputs baked at once (child processes)
  bool fail_fast = false;                     // stop starting inputs after a failure
  bool timings = true;  // false: report entries without wall-clock fields (StripTimings)
  AnalysisOptions analysis;
  BakeWriteOptions write;
  // Canonical text of every setting that can change the output bytes (the CLI serializes all
  // of its options but those that cannot: tools/cmd_bake.cpp). Part of the cache key.
  std::string settings_key;
  std::filesystem::path tool;  // the executable, listed in the depfile
};

struct BakeJob {
  std::filesystem::path input, glb, drc;  // drc empty: none
};

}  // namespace st
