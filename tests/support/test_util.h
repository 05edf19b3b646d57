#pragma once
// Test helpers: run the CLI in-process, find test data and shared meshes, temp folders.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/mesh.h"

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
// ../shared/assets/meshes/<name> beside the source tree (STEREOTOON_SHARED_MESHES overrides);
// when it is missing there, the repository's own copy of that mesh if it has one (meshes whose
// licence allows it: Spot, public domain, is assets/spot.obj), so tests on them run for
// someone who cloned the project alone.
std::filesystem::path SharedMeshPath(const std::string& name);
// ../shared/<relative> beside the source tree, or $STEREOTOON_SHARED/<relative> (the oracle
// data, the textured assets...).
std::filesystem::path SharedPath(const std::string& relative);
// tests/data/textured/<name>: the textured Spot (public domain; tests/data/textured/SOURCES.md),
// copied from ../shared/assets/textured so that glTF tests run without the shared folder.
std::filesystem::path TexturedAssetPath(const std::string& name);
// CI=true in the environment: shared data must be there (a missing file fails the test).
bool RunningInCi();

// Skips the current test (GTEST_SKIP, which CTest reports as skipped) when `path` does not
// exist, saying which file and how to get it; under CI=true fails it instead. Use at the start
// of a test body, or before the first use of the file.
#define ST_REQUIRE_FILE(file)                                                                \
  do {                                                                                       \
    const std::filesystem::path st_required_ = (file);                                      \
    if (!std::filesystem::exists(st_required_)) {                                            \
      if (::st::test::RunningInCi())                                                         \
        FAIL() << "CI=true but the test data " << st_required_                              \
               << " is missing: CI must have ../shared beside the checkout";                 \
      GTEST_SKIP() << "needs " << st_required_                                               \
                   << " (the shared data beside the checkout: ../shared, or "                \
                      "STEREOTOON_SHARED_MESHES=/path/to/meshes)";                           \
    }                                                                                        \
  } while (0)
#define ST_REQUIRE_SHARED_MESH(name) ST_REQUIRE_FILE(::st::test::SharedMeshPath(name))
// The whole file as bytes ("" when it cannot be read).
std::string ReadAll(const std::filesystem::path& path);

// Writes `mesh` as a plain OBJ (v and f lines, 9 significant digits).
void WriteObj(const Mesh& mesh, const std::filesystem::path& path);
// A fresh empty folder under the system temp dir, unique per test. Removed when the test (or,
// made outside a test, the program) passes; kept on failure or with STEREOTOON_KEEP_TEST_DIRS.
std::filesystem::path MakeTempDir(const std::string& tag);

// Share of a's set pixels (masks of w × h, row-major) with a set pixel of b within `radius`
// pixels (Chebyshev; 0: the same pixel); `empty` when a has none.
double MaskCoveredWithin(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                         int w, int h, int radius, double empty = 1.0);

}  // namespace st::test
