// The mesh readers and statistics through the command line (`stereotoon inspect`): every bad
// file of tests/mesh/bad_mesh_files.h refused with exit 2 and its message on stderr, and the
// shared meshes' `inspect --json` against ../shared/assets/meshes/SOURCES.md. Apart from
// test_mesh so that the readers' own tests link the mesh library only (issue 20).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "mesh/bad_mesh_files.h"
#include "support/test_util.h"

namespace st::test {
namespace {

// A bad file through the command line: exit 2, "error:" and the reader's message (the path,
// then `location`) on stderr, no stdout. The library's message itself: ExpectBadFile
// (tests/mesh/read_test_util.h).
void ExpectBadFileThroughCli(const BadFile& b) {
  const auto path = DataPath(std::string("bad/") + b.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string where = path.string() + b.location;
  CliResult cli = RunCli({"inspect", path.string()});
  EXPECT_EQ(cli.code, 2) << cli.err;
  EXPECT_NE(cli.err.find("error: " + where), std::string::npos) << cli.err;
  EXPECT_EQ(cli.out, "");
}

// Every reader's bad files, in one list (their names differ by extension).
std::vector<BadFile> AllBadFiles() {
  std::vector<BadFile> all;
  for (std::span<const BadFile> list :
       {std::span<const BadFile>(kBadObjFiles), std::span<const BadFile>(kBadOffFiles),
        std::span<const BadFile>(kBadPlyFiles), std::span<const BadFile>(kBadStlFiles)})
    all.insert(all.end(), list.begin(), list.end());
  return all;
}

class ReadBadCli : public ::testing::TestWithParam<BadFile> {};
TEST_P(ReadBadCli, InspectRefusesWithLocation) {
  ExpectBadFileThroughCli(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Files, ReadBadCli, ::testing::ValuesIn(AllBadFiles()),
                         [](const auto& p) { return BadFileTestName(p); });

struct Expected {
  const char* file;
  std::size_t vertices, used, triangles;
  bool closed;
  std::size_t loops, boundary_edges, nm_edges, nm_verts;
  bool oriented;
  std::size_t components;
  int genus;  // -1: null
  std::size_t duplicates, unreferenced;
};

// Copied from the table in SOURCES.md (the source of truth for these files).
const Expected kTable[] = {
    {"fandisk.obj", 6475, 6475, 12946, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"homer.obj", 6002, 6002, 12000, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"knot1.obj", 3200, 3200, 6400, true, 0, 0, 0, 0, true, 1, 1, 0, 0},
    {"kuka-kr16-robot.obj", 12193, 12193, 24027, false, 31, 367, 0, 8, true, 25, -1, 0, 0},
    {"spot.obj", 11533, 11533, 23062, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"stanford-bunny.obj", 35947, 34834, 69451, false, 5, 223, 0, 0, true, 1, -1, 0, 1113},
    {"stanford-dragon-res2.obj", 100250, 100207, 202520, true, 0, 0, 2534, 16, true, 7, -1, 1489,
     43},
    {"steins-asteroid.obj", 29074, 29074, 58144, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
};

class SharedMeshStats : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedMeshStats, MatchesSourcesTable) {
  const Expected& e = GetParam();
  ST_REQUIRE_SHARED_MESH(e.file);
  auto r = RunCli({"inspect", "--json", SharedMeshPath(e.file).string()});
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], e.vertices);
  EXPECT_EQ(j["vertices_used"], e.used);
  EXPECT_EQ(j["unreferenced_vertices"], e.unreferenced);
  EXPECT_EQ(j["triangles"], e.triangles);
  EXPECT_EQ(j["closed"], e.closed);
  EXPECT_EQ(j["boundary_loops"], e.loops);
  EXPECT_EQ(j["boundary_edges"], e.boundary_edges);
  EXPECT_EQ(j["nonmanifold_edges"], e.nm_edges);
  EXPECT_EQ(j["nonmanifold_vertices"], e.nm_verts);
  EXPECT_EQ(j["oriented"], e.oriented);
  EXPECT_EQ(j["components"], e.components);
  EXPECT_EQ(j["duplicate_triangles"], e.duplicates);
  EXPECT_EQ(j["degenerate_triangles"], 0);
  if (e.genus < 0)
    EXPECT_TRUE(j["genus"].is_null());
  else
    EXPECT_EQ(j["genus"], e.genus);
}

INSTANTIATE_TEST_SUITE_P(All, SharedMeshStats, ::testing::ValuesIn(kTable), [](const auto& info) {
  std::string n = info.param.file;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

}  // namespace
}  // namespace st::test
