// Repeated loads in one process (a batch of meshes, bench_read_mesh's iterations) reuse the
// memory the previous load freed: the heap levels off after a few loads. Session 12's
// scratch scopes (2 MiB-aligned blocks rounded up to whole huge pages, made beside the mesh's
// own arrays) left glibc's heap in pieces that the next load's aligned blocks did not fit, so
// it grew ~12 MB a load for ten loads (spot-loop2.obj: 61 -> 250 MB resident), each load
// first-touching fresh pages (docs/benchmarks.md "Session 13 (issue 20, io)").
//
// The loads run on one thread. With more, the heap's size depends on the scheduler: a thread
// that finds its arena locked by another is given a further arena (glibc's arena_get2), so on
// a loaded machine the same ten loads were spread over more arenas and held 44 -> 135 MB in one
// of twelve runs (four busy loops beside the test on two cores; the project's CI failed on it).
// The layout that the scratch scopes broke is one arena's, so one thread shows it (the tool
// itself keeps every thread in one arena, core/limit_malloc_arenas.h, but in a test binary
// the OpenMP threads of earlier tests may hold arenas of their own already). Where the
// heap starts is random (ASLR), and so is how the 2 MiB-aligned blocks fall in it: with the
// scratch scopes 10 of 14 runs grew by 10-16 MB a load to the tenth (49 -> 179 MB), the others
// levelled off at 77 MB from the fourth load; without them every run levels off at 54-55 MB
// by the fourth load (36 MB after the first).
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/large_blocks_on_huge_pages.h"
#include "core/parallel.h"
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

// Sets the thread count for a scope and restores it.
struct ThreadCountScope {
  explicit ThreadCountScope(int n) : before(ThreadCount()) { SetThreadCount(n); }
  ~ThreadCountScope() { SetThreadCount(before); }
  const int before;
};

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
  const ThreadCountScope one_thread(1);
  std::size_t heap[10] = {}, most = 0;
  for (int i = 0; i < 10; ++i) {
    {  // freed before measuring, as a batch frees each mesh
      Result<LoadedMesh> m = LoadMesh(path);
      ASSERT_TRUE(m.ok()) << m.status().message();
      EXPECT_EQ(m->mesh.triangle_count(), fine.triangle_count());
    }
    heap[i] = HeapBytes();
    most = std::max(most, heap[i]);
  }
  // Ten loads hold at most 2.5 times what one did, and the last four took no more than 2 MiB.
  EXPECT_LE(most, heap[0] * 5 / 2) << "heap after 1 load " << heap[0] << " B, most " << most;
  EXPECT_LE(heap[9], heap[5] + (std::size_t{2} << 20))
      << "heap after 6 loads " << heap[5] << " B, after 10 " << heap[9] << " B: still growing";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
