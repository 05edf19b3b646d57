#pragma once
// Which input goes to which output, checked before any work (docs/pipeline.md "Batch runs",
// docs/robustness.md "Inputs and outputs"):
// - no output (.glb, .drc, report, depfile) is the same file as an input (mesh, views file,
//   files an input refers to) or as another output (core/check_outputs.h): Code::kUsage;
// - in a batch, inputs that map to the same output (a/m.obj and b/m.obj, m.obj and m.ply) are
//   refused with every collision listed (Code::kUsage), unless keep_tree names each output
//   after its input's path relative to the deepest folder containing every input
//   (DIR/a/m.glb, DIR/b/m.glb).

#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"
#include "pipeline/bake_settings.h"

namespace st {

// Every file a bake of `input` reads besides the views file: the input itself and the files it
// refers to (glTF buffers and images, OBJ material libraries and textures, once read). Used by
// the same-file check, the cache key and the depfile.
std::vector<std::filesystem::path> BakeInputFiles(const std::filesystem::path& input);

// The mesh files of the inputs (folders expanded, name order) with their outputs, after the
// checks above. Code::kUsage for command-line problems, kInvalidInput when a folder holds no
// mesh.
Result<std::vector<BakeJob>> PlanBakeJobs(const BakeBatchSettings& settings);


// The cache key of one job (bake_cache.h): its input files' bytes, the views file's, and the
// settings. Code::kInvalidInput when an input cannot be read.
Result<std::string> BakeJobCacheKey(const BakeBatchSettings& settings, const BakeJob& job);

}  // namespace st
