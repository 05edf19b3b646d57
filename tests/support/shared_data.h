#pragma once
// The team's reference data in the shared folder (../shared beside the source tree, or
// STEREOTOON_SHARED): the trimesh2/rtsc oracle files. A test that needs one checks it with the
// one skip helper, ST_REQUIRE_FILE (test_util.h): a skip with the reason without the shared
// folder (README command 2 passes for someone who cloned the project alone), a failure under
// CI=true.
//
//   TEST(X, Y) {
//     const auto path = st::test::OraclePath("spot.curv.csv.gz");
//     ST_REQUIRE_FILE(path);
//     ...
//   }

#include <filesystem>
#include <string>

#include "support/test_util.h"

namespace st::test {

// <shared>/oracle/<name> (the trimesh2/rtsc reference data, oracle/README.md there).
std::filesystem::path OraclePath(const std::string& name);

}  // namespace st::test
