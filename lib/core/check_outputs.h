#pragma once
// Refusing to destroy the user's files (issue 25; docs/robustness.md "Inputs and outputs").
// Before any work, a command checks that no output it is about to write is one of its inputs
// and that no two outputs are the same file. "The same file" means the same device and
// inode (stat(2), which follows symlinks, sees hard links and resolves `..`) for files that
// exist, and the same lexically normal absolute path with symlinked folders resolved
// (std::filesystem::weakly_canonical) for outputs that do not exist yet.

#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"

namespace st {

// A file a command reads or writes, with the role shown to the user ("input mesh",
// "--views", "-o", "--report", "glTF buffer"...).
struct NamedFile {
  std::string role;
  std::filesystem::path path;
};

// True when `a` and `b` are the same file as above.
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

// Code::kUsage naming both files of the first output that is an input, or that another output
// also names; Ok otherwise. Empty paths are ignored.
Status CheckOutputsAgainstInputs(const std::vector<NamedFile>& inputs,
                                 const std::vector<NamedFile>& outputs);

}  // namespace st
