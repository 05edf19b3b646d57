// `stereotoon curvature` and its CSV contract (interfaces.md "Curvature CSV").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "support/test_util.h"

namespace st {
namespace {

const char* kHeader = "i,nx,ny,nz,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,dc0,dc1,dc2,dc3,area,K,K_smooth";

struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;
  bool crlf = false;
};

Csv ReadCsv(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Csv c;
  c.crlf = text.find('\r') != std::string::npos;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, c.header);
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::istringstream f(line);
    std::string cell;
    while (std::getline(f, cell, ',')) row.push_back(std::stod(cell));
    c.rows.push_back(row);
  }
  return c;
}

// Octahedron (radius 1) + one vertex no face uses, in the middle of the file.
void WriteOctahedron(const std::filesystem::path& p) {
  std::ofstream o(p);
  o << "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 9 9 9\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
       "f 1 3 6\nf 3 2 6\nf 2 5 6\nf 5 1 6\nf 3 1 7\nf 2 3 7\nf 5 2 7\nf 1 5 7\n";
}

TEST(CurvatureCli, CsvContractWithUnreferencedVertex) {
  const auto dir = test::MakeTempDir("curv_cli");
  WriteOctahedron(dir / "octa.obj");
  const auto csv = dir / "out.csv";
  auto r = test::RunCli({"curvature", (dir / "octa.obj").string(), "--csv", csv.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  Csv c = ReadCsv(csv);
  EXPECT_EQ(c.header, kHeader);
  EXPECT_FALSE(c.crlf);
  ASSERT_EQ(c.rows.size(), 7u);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    ASSERT_EQ(c.rows[i].size(), 19u);
    EXPECT_EQ(c.rows[i][0], static_cast<double>(i));
    for (double x : c.rows[i]) ASSERT_TRUE(std::isfinite(x));
  }
  for (std::size_t k = 1; k < 19; ++k) EXPECT_EQ(c.rows[3][k], 0) << k;
  // Vertex 0 = (1,0,0): outward normal, convex (positive) curvature; its area is a third
  // of each of its 4 equilateral faces (area √3/2 each).
  EXPECT_NEAR(c.rows[0][1], 1, 1e-8);
  EXPECT_GT(c.rows[0][4], 0);
  EXPECT_GT(c.rows[0][5], 0);
  EXPECT_NEAR(c.rows[0][16], 4 * (std::sqrt(3.0) / 2) / 3, 1e-8);
  std::filesystem::remove_all(dir);
}

TEST(CurvatureCli, SubdivideRowsAreTheSubdividedVertices) {
  const auto dir = test::MakeTempDir("curv_cli_sub");
  WriteOctahedron(dir / "octa.obj");
  const auto csv = dir / "out.csv";
  auto r = test::RunCli({"curvature", (dir / "octa.obj").string(), "--csv", csv.string(),
                         "--subdivide", "2", "--smooth-iterations", "0", "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  Csv c = ReadCsv(csv);
  // 7 vertices + 12 edges, then + 48 edges: 67 rows; the unreferenced vertex keeps row 3.
  ASSERT_EQ(c.rows.size(), 67u);
  for (std::size_t k = 1; k < 19; ++k) EXPECT_EQ(c.rows[3][k], 0) << k;
  for (const auto& row : c.rows) EXPECT_EQ(row[17], row[18]);  // no smoothing: K_smooth = K
  std::filesystem::remove_all(dir);
}

TEST(CurvatureCli, ThreadCountDoesNotChangeTheBytes) {
  const auto dir = test::MakeTempDir("curv_cli_thr");
  WriteOctahedron(dir / "octa.obj");
  std::string out[2];
  for (int i = 0; i < 2; ++i) {
    const auto csv = dir / ("out" + std::to_string(i) + ".csv");
    auto r = test::RunCli({"curvature", (dir / "octa.obj").string(), "--csv", csv.string(),
                           "--subdivide", "6", "--threads", i == 0 ? "1" : "3", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    std::ifstream in(csv, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[i] = ss.str();
  }
  // 16387 rows (the subdivided octahedron and the unreferenced vertex): three of the writer's
  // 8192-row blocks, formatted in parallel and written in order.
  EXPECT_EQ(std::count(out[0].begin(), out[0].end(), '\n'), 1 + 16387);
  EXPECT_EQ(out[0], out[1]);
  std::filesystem::remove_all(dir);
}

TEST(CurvatureCli, SharedBunnyRowsAreFileVertexRecords) {
  const auto mesh = test::SharedMeshPath("stanford-bunny.obj");
  ST_REQUIRE_FILE(mesh);
  const auto dir = test::MakeTempDir("curv_cli_bunny");
  const auto csv = dir / "bunny.csv";
  auto r = test::RunCli({"curvature", mesh.string(), "--csv", csv.string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  Csv c = ReadCsv(csv);
  // SOURCES.md: 35947 vertex records, 34834 used (open, 5 boundary loops).
  ASSERT_EQ(c.rows.size(), 35947u);
  std::size_t zeros = 0;
  for (const auto& row : c.rows) {
    bool all_zero = true;
    for (std::size_t k = 1; k < row.size(); ++k) {
      ASSERT_TRUE(std::isfinite(row[k]));
      all_zero = all_zero && row[k] == 0;
    }
    zeros += all_zero;
  }
  EXPECT_EQ(zeros, 35947u - 34834u);
  std::filesystem::remove_all(dir);
}

// --areas picks the corner-area rule: a flat triangular bipyramid, whose triangles are
// obtuse at the poles (about 117°), gives different areas; an unknown name is a usage error.
TEST(CurvatureCli, AreasOption) {
  const auto dir = test::MakeTempDir("curv_cli_areas");
  {
    std::ofstream o(dir / "flat.obj");
    o << "v 1 0 0\nv -0.5 0.8660254 0\nv -0.5 -0.8660254 0\nv 0 0 0.2\nv 0 0 -0.2\n"
         "f 1 2 4\nf 2 3 4\nf 3 1 4\nf 2 1 5\nf 3 2 5\nf 1 3 5\n";
  }
  const auto in = (dir / "flat.obj").string();
  const auto a = (dir / "a.csv").string(), b = (dir / "b.csv").string();
  ASSERT_EQ(test::RunCli({"curvature", in, "--csv", a}).code, 0);
  ASSERT_EQ(test::RunCli({"curvature", in, "--csv", b, "--areas", "meyer"}).code, 0);
  const Csv ca = ReadCsv(a), cb = ReadCsv(b);
  ASSERT_EQ(ca.rows.size(), 5u);
  // Pole vertex 3 is the obtuse corner of its three triangles: Meyer gives it half of each,
  // trimesh2 more than half.
  double total_a = 0, total_b = 0;
  for (std::size_t v = 0; v < 5; ++v) {
    total_a += ca.rows[v][16];
    total_b += cb.rows[v][16];
  }
  EXPECT_NEAR(total_a, total_b, 1e-6 * total_a);  // both tile the surface
  EXPECT_GT(ca.rows[3][16], cb.rows[3][16] * 1.01);
  const auto bad = test::RunCli({"curvature", in, "--csv", a, "--areas", "voronoi"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--areas"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

TEST(CurvatureCli, Errors) {
  const auto dir = test::MakeTempDir("curv_cli_err");
  EXPECT_EQ(
      test::RunCli({"curvature", (dir / "missing.obj").string(), "--csv", (dir / "o.csv").string()})
          .code,
      2);
  WriteOctahedron(dir / "octa.obj");
  EXPECT_EQ(test::RunCli({"curvature", (dir / "octa.obj").string()}).code, 1);
  EXPECT_EQ(test::RunCli({"curvature", (dir / "octa.obj").string(), "--csv",
                          (dir / "o.csv").string(), "--subdivide", "-1"})
                .code,
            1);
  EXPECT_EQ(test::RunCli({"curvature", (dir / "octa.obj").string(), "--csv",
                          (dir / "no" / "such" / "dir" / "o.csv").string()})
                .code,
            4);
  // A tetrahedron with one triangle repeated: repaired by default, refused with --strict.
  {
    std::ofstream o(dir / "dup.obj");
    o << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
         "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 3 1 4\n";
  }
  const auto dup = (dir / "dup.obj").string(), out = (dir / "dup.csv").string();
  auto strict = test::RunCli({"curvature", dup, "--csv", out, "--strict"});
  EXPECT_EQ(strict.code, 2) << strict.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  auto repaired = test::RunCli({"curvature", dup, "--csv", out});
  EXPECT_EQ(repaired.code, 0) << repaired.err;
  EXPECT_EQ(ReadCsv(out).rows.size(), 4u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
