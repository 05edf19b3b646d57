#pragma once
// Tests that need the team's shared data (../shared beside the source tree: the meshes in
// assets/meshes, the reference data in oracle/). Without it a test reports a skip with the
// reason, so that README command 2 passes for someone who cloned the project alone; under
// CI=true (the CI job has the data) a missing file is a failure instead.
//
//   TEST(X, Y) {
//     const auto path = st::test::OraclePath("spot.curv.csv.gz");
//     ST_REQUIRE_SHARED_FILE(path);
//     ...
//   }

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace st::test {

// True when the environment says this is the CI job (CI=true or CI=1).
inline bool RunningInCi() {
  const char* ci = std::getenv("CI");
  return ci && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

// ../shared beside the source tree; STEREOTOON_SHARED overrides.
std::filesystem::path SharedRoot();
// <shared>/oracle/<name> (the trimesh2/rtsc reference data, oracle/README.md there).
std::filesystem::path OraclePath(const std::string& name);

}  // namespace st::test

// Skips the current test (returns from it) when `required_file` does not exist, with the reason;
// fails instead under CI=true.
#define ST_REQUIRE_SHARED_FILE(required_file)                                                       \
  do {                                                                                     \
    const std::filesystem::path st_required_path_ = (required_file);                                \
    if (!std::filesystem::exists(st_required_path_)) {                                     \
      if (::st::test::RunningInCi()) {                                                     \
        FAIL() << "shared test data missing under CI=true: " << st_required_path_.string(); \
      }                                                                                    \
      GTEST_SKIP() << "shared test data not found: " << st_required_path_.string()         \
                   << " (clone the team's shared folder beside the source tree, or set "   \
                      "STEREOTOON_SHARED)";                                                \
    }                                                                                      \
  } while (0)
