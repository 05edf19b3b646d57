// Input budgets (issue 11; docs/robustness.md "Limits"): declared counts above the budget
// are refused before allocating, for every reader; `--max-triangles` sets the budget; the
// Draco pre-parse bounds what the decoder may allocate by the budget and by the file size.
#include <gtest/gtest.h>

#include <fstream>

#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "cli.h"
#include "mesh/read_mesh.h"
#include "robustness/limited_run.h"
#include "support/shapes.h"
#include "support/test_util.h"
#include "view/views_file.h"

namespace st {
namespace {

namespace fs = std::filesystem;

bool Has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The cube of tests/data/good has 8 vertices and 6 quads = 12 triangles in every format.
const char* kCubes[] = {"cube.obj", "cube.ply",       "cube_le.ply",    "cube_be.ply",
                        "cube.off", "cube_ascii.stl", "cube_binary.stl"};

TEST(Limits, MeshReadersRefuseTrianglesAboveTheBudget) {
  for (const char* name : kCubes) {
    SCOPED_TRACE(name);
    ReadOptions o;
    o.max_faces = 11;
    Result<Mesh> r = ReadMesh(test::DataPath(std::string("good/") + name), o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), Code::kInvalidInput);
    EXPECT_TRUE(Has(r.status().message(), "budget")) << r.status().message();
    o.max_faces = 12;
    EXPECT_TRUE(ReadMesh(test::DataPath(std::string("good/") + name), o).ok());
  }
}

TEST(Limits, MeshReadersRefuseVerticesAboveTheBudget) {
  for (const char* name : kCubes) {
    SCOPED_TRACE(name);
    ReadOptions o;
    o.max_vertices = 7;
    Result<Mesh> r = ReadMesh(test::DataPath(std::string("good/") + name), o);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(Has(r.status().message(), "budget")) << r.status().message();
    o.max_vertices = 8;
    EXPECT_TRUE(ReadMesh(test::DataPath(std::string("good/") + name), o).ok());
  }
}

TEST(Limits, DefaultBudgetIsProcessWideAndResettable) {
  EXPECT_EQ(ReadOptions{}.max_faces, ReadBudget{}.max_faces);
  SetDefaultReadBudget(BudgetForTriangles(5));
  EXPECT_EQ(ReadOptions{}.max_faces, 5u);
  EXPECT_EQ(ReadOptions{}.max_vertices, 15u);
  EXPECT_FALSE(ReadMesh(test::DataPath("good/cube.obj")).ok());
  SetDefaultReadBudget({});
  EXPECT_TRUE(ReadMesh(test::DataPath("good/cube.obj")).ok());
  EXPECT_EQ(BudgetForTriangles(~0ull).max_vertices, ~0ull);  // saturates
}

TEST(Limits, CliMaxTrianglesAppliesToEveryMeshFormat) {
  for (const char* name : kCubes) {
    SCOPED_TRACE(name);
    const std::string path = test::DataPath(std::string("good/") + name).string();
    test::CliResult r = test::RunCli({"inspect", path, "--max-triangles", "11"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(Has(r.err, path) && Has(r.err, "--max-triangles")) << r.err;
    EXPECT_EQ(test::RunCli({"inspect", path, "--max-triangles", "12"}).code, 0);
  }
  // The budget of one call does not leak into the next (tests run Main repeatedly).
  EXPECT_EQ(test::RunCli({"inspect", test::DataPath("good/cube.obj").string()}).code, 0);
  EXPECT_EQ(
      test::RunCli({"inspect", test::DataPath("good/cube.obj").string(), "--max-triangles", "0"})
          .code,
      1);  // not a positive number: usage error
}

// Triangles of the committed tiny bake (all three files hold the same mesh).
std::size_t TinyTriangles() {
  Result<BakedAsset> a = ReadBakedFile(test::DataPath("good/tiny_raw.glb"));
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.ok() ? a->triangles.size() : 0;
}

TEST(Limits, BakedReaderRefusesTrianglesAboveTheBudget) {
  const std::size_t t = TinyTriangles();
  ASSERT_GE(t, 4u);
  for (const char* name : {"tiny.glb", "tiny_raw.glb", "tiny.drc"}) {
    SCOPED_TRACE(name);
    const fs::path path = test::DataPath(std::string("good/") + name);
    ReadOptions o;
    o.max_faces = t - 1;
    Result<BakedAsset> r = ReadBakedFile(path, nullptr, o);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(Has(r.status().message(), "budget")) << r.status().message();
    o.max_faces = t;
    EXPECT_TRUE(ReadBakedFile(path, nullptr, o).ok());
    // Through the CLI, for inspect, render and verify alike.
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"inspect", path.string()},
          std::vector<std::string>{"verify", path.string()},
          std::vector<std::string>{"render", path.string(), "-o", "/nonexistent/x.png"}}) {
      bool built = false;  // render/verify are left out of the sanitizer build
      for (const cli::CommandSpec& spec : cli::Registry()) built |= spec.name == cmd[0];
      if (!built) continue;
      std::vector<std::string> args = cmd;
      args.insert(args.end(), {"--max-triangles", std::to_string(t - 1)});
      test::CliResult c = test::RunCli(args);
      EXPECT_EQ(c.code, 2) << cmd[0] << ": " << c.err;
      EXPECT_TRUE(Has(c.err, "budget")) << c.err;
    }
  }
}

TEST(Limits, BakedReaderRefusesVerticesAboveTheBudget) {
  for (const char* name : {"tiny.glb", "tiny_raw.glb", "tiny.drc"}) {
    SCOPED_TRACE(name);
    ReadOptions o;
    o.max_vertices = 4;  // the tiny bake has 5
    Result<BakedAsset> r = ReadBakedFile(test::DataPath(std::string("good/") + name), nullptr, o);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(Has(r.status().message(), "budget")) << r.status().message();
  }
}

TEST(Limits, DracoPreParseReadsTheDeclaredCounts) {
  const std::size_t t = TinyTriangles();
  Result<BakedAsset> a = ReadBakedFile(test::DataPath("good/tiny.drc"));
  ASSERT_TRUE(a.ok());
  Result<DracoHeaderInfo> h =
      CheckDracoBitstream(test::ReadAll(test::DataPath("good/tiny.drc")), {});
  ASSERT_TRUE(h.ok()) << h.status().message();
  EXPECT_EQ(h->version_major, 2);
  EXPECT_EQ(h->version_minor, 2);
  EXPECT_TRUE(h->edgebreaker);
  EXPECT_GT(h->metadata_bytes, 100u);  // the keyframe record lives there
  EXPECT_EQ(h->faces, t);
  EXPECT_GE(h->vertices, a->positions.size());
  EXPECT_LE(h->vertices, a->positions.size() + h->faces);
}

// The densest bitstream we can make: a flat regular grid with constant normals and no other
// attribute (connectivity and positions all but perfectly predicted). It must pass the
// pre-parse with a wide margin below kDracoMaxTrianglesPerByte.
TEST(Limits, DensestRealEncodingIsFarBelowTheBytesBound) {
  const Mesh grid = test::Grid(1.0, 200, nullptr);  // 80,000 triangles
  BakedAsset a;
  for (const auto& p : grid.positions) a.positions.push_back(p.cast<float>());
  a.normals.assign(a.positions.size(), Eigen::Vector3f(0, 0, 1));
  a.triangles = grid.triangles;
  a.keyframes.resize(1);
  for (int speed : {0, 5, 10}) {
    SCOPED_TRACE(speed);
    BakeWriteOptions w;
    w.draco_speed = speed;
    Result<std::vector<std::uint8_t>> drc = EncodeDrc(a, w);
    ASSERT_TRUE(drc.ok()) << drc.status().message();
    const std::string bytes(drc->begin(), drc->end());
    Result<DracoHeaderInfo> h = CheckDracoBitstream(bytes, {});
    ASSERT_TRUE(h.ok()) << h.status().message();
    EXPECT_EQ(h->faces, a.triangles.size());
    const double per_byte = double(h->faces) / double(h->payload_bytes);
    RecordProperty("triangles_per_byte_speed_" + std::to_string(speed), std::to_string(per_byte));
    std::printf("speed %d: %zu bytes, %.2f triangles per payload byte\n", speed, bytes.size(),
                per_byte);
    EXPECT_LT(per_byte * 16, double(kDracoMaxTrianglesPerByte));
    EXPECT_TRUE(ReadBaked(bytes, "grid.drc").ok());
  }
}

// A 60-byte-scale bitstream declaring a billion triangles is refused by the bytes bound
// even when the budget would allow it, before the decoder allocates: the run fits in 256 MiB.
TEST(Limits, HugeDeclaredDracoCountsAreRefusedBeforeAllocating) {
  const fs::path work = test::MakeTempDir("limits");
  for (const char* bad : {"bad/drc_huge_faces.drc", "bad/glb_draco_huge_faces.glb",
                          "bad/drc_metadata_entry_huge.drc", "bad/drc_metadata_count_huge.drc"}) {
    SCOPED_TRACE(bad);
    test::LimitedRunOptions o;
    o.cwd = work;
    o.address_space_bytes = 256ull << 20;
    if (test::UnderAddressSanitizer()) o.address_space_bytes = 64ull << 20;  // per allocation
    const test::LimitedRunResult r = test::RunLimited(
        {"inspect", test::DataPath(bad).string(), "--max-triangles", "4000000000"}, o);
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(Has(r.err, "too large to allocate")) << r.err;  // refused, not failed
  }
  fs::remove_all(work);
}

// A views file is a few kilobytes; one larger than kMaxViewsFileBytes is refused unread
// (the JSON DOM would take up to ~64 bytes per byte).
TEST(Limits, OversizedViewsFileIsRefusedUnread) {
  const fs::path dir = test::MakeTempDir("views");
  const fs::path p = dir / "huge.json";
  {
    std::ofstream f(p, std::ios::binary);
    f << "{\"keyframes\": [{\"eye\": [0, 0, 3], \"target\": [0, 0, 0]}]";
    f << std::string(kMaxViewsFileBytes, ' ') << "}";
  }
  Bounds b;
  b.max = {1, 1, 1};
  Result<Views> v = LoadViews(p, b);
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(Has(v.status().message(), "larger than any views file")) << v.status().message();
  const std::string text = test::ReadAll(p);
  EXPECT_FALSE(ParseViews(text, "huge.json", b).ok());
  EXPECT_TRUE(ParseViews(text.substr(0, 60) + "}", "small.json", b).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
