// Repeated loads in one process (a batch of meshes, bench_read_mesh's iterations) reuse the
// memory the previous load freed: the heap levels off after a few loads. Session 12's
// scratch scopes (2 MiB-aligned blocks rounded up to whole huge pages, made beside the mesh's
// own arrays) left glibc's heap in pieces that the next load's aligned blocks did not fit, so
// it grew ~12 MB a load for ten loads (spot-loop2.obj: 61 -> 250 MB resident), each load
// first-touching fresh pages (docs/benchmarks.md "Session 13 (issue 20, io)").
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/large_blocks_on_huge_pages.h"
#include "mesh/load_mesh.h"
#include "mesh/read_mesh.h"
#include "mesh/subdivide_loop.h"
#include "support/test_util.h"

namespace st {
namespace {

// The mesh as a binary little-endian PLY (float positions, uchar/int faces).
void WriteBinaryPly(const Mesh& m, const std::filesystem::path& path) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(m.triangle_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.positions) {
    const float f[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                        static_cast<float>(p.z())};
    s.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  for (const Tri& t : m.triangles) {
    s += '\x03';
    std::int32_t v[3] = {static_cast<std::int32_t>(t[0]), static_cast<std::int32_t>(t[1]),
                         static_cast<std::int32_t>(t[2])};
    s.append(reinterpret_cast<const char*>(v), sizeof v);
  }
  std::ofstream(path, std::ios::binary) << s;
}

// Bytes glibc holds for the heap: the main arena, other arenas and mmapped blocks.
std::size_t HeapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.arena + m.hblkhd;
}

TEST(LoadMesh, RepeatedLoadsReuseTheHeap) {
  if (!LargeBlocksOnHugePages::Available()) GTEST_SKIP() << "sanitizer build or not Linux";
  const std::filesystem::path dir = test::MakeTempDir("load_heap");
  const std::filesystem::path path = dir / "sphere.ply";
  // The Bake budget's mesh: spot.obj after two Loop steps, 184,498 vertices, 368,992 triangles
  // (vertex arrays of 738 KB, corners of 8.9 MB).
  Result<Mesh> spot = ReadMesh(test::SharedMeshPath("spot.obj"));
  ASSERT_TRUE(spot.ok()) << spot.status().message();
  const Mesh fine = SubdivideLoop(*spot, 2);
  WriteBinaryPly(fine, path);
  std::size_t after_first = 0, most = 0;
  for (int i = 0; i < 10; ++i) {
    {  // freed before measuring, as a batch frees each mesh
      Result<LoadedMesh> m = LoadMesh(path);
      ASSERT_TRUE(m.ok()) << m.status().message();
      EXPECT_EQ(m->mesh.triangle_count(), fine.triangle_count());
    }
    if (i == 0) after_first = HeapBytes();
    most = std::max(most, HeapBytes());
  }
  // Ten loads hold at most 2.5 times what one did: 43 -> 77 MB here, a plateau from the sixth
  // load on (the scratch scopes: 52 -> 184 MB, still growing at the tenth).
  EXPECT_LE(most, after_first * 5 / 2)
      << "heap after 1 load " << after_first << " B, most after 10: " << most << " B";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
