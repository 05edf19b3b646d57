#pragma once
// Test helpers: run the CLI in-process, find test data and shared meshes, temp folders.

#include <filesystem>
#include <string>
#include <vector>

namespace st::test {

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs `stereotoon args...` in-process (st::cli::Main).
CliResult RunCli(const std::vector<std::string>& args);
// Runs the real binary as a subprocess (for end-to-end tests): stdout and stderr captured.
CliResult RunBinary(const std::vector<std::string>& args);

// tests/data/<name>
std::filesystem::path DataPath(const std::string& name);
// ../shared/assets/meshes/<name> beside the source tree (STEREOTOON_SHARED_MESHES overrides).
std::filesystem::path SharedMeshPath(const std::string& name);
// The whole file as bytes ("" when it cannot be read).
std::string ReadAll(const std::filesystem::path& path);
// A fresh empty folder under the system temp dir, unique per test.
std::filesystem::path MakeTempDir(const std::string& tag);

}  // namespace st::test
