// Mesh readers (lib/mesh/read_*.cpp): parse speed in bytes/s from memory (no disk), on an
// icosphere of 20·4^7 = 327,680 triangles written in every format. The brief asks >= 10 MB/s.
//
// Files named with --mesh-files=A,B,... (issue 20's reader rows; scripts/bench-suite.py passes
// spot.obj after two Loop steps as OBJ, binary PLY and binary STL) add, per file:
//   BM_InspectFile/<name>: what `stereotoon inspect` computes (read from the page cache,
//     statistics, weld, statistics of the welded mesh when something was welded);
//   BM_LoadFile/<name>: LoadMesh, what every command that processes a mesh does (read,
//     statistics, weld, checks and repair).
// bytes_per_second is the file size over the wall time.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/load_mesh.h"
#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "mesh/repair_mesh.h"
#include "mesh/weld_vertices.h"
#include "support/shapes.h"

namespace {

const st::Mesh& Sphere() {
  static const st::Mesh m = st::test::Icosphere(1.0, 7);
  return m;
}

void AppendG(std::string& s, double d) {
  char b[32];
  int n = std::snprintf(b, sizeof b, "%.9g", d);
  s.append(b, static_cast<size_t>(n));
}

std::string Text(st::MeshFormat f) {
  const st::Mesh& m = Sphere();
  std::string s;
  if (f == st::MeshFormat::kPly) {
    s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
        std::to_string(m.triangle_count()) +
        "\nproperty list uchar int vertex_indices\nend_header\n";
  } else if (f == st::MeshFormat::kOff) {
    s = "OFF\n" + std::to_string(m.vertex_count()) + " " + std::to_string(m.triangle_count()) +
        " 0\n";
  } else if (f == st::MeshFormat::kStl) {
    s = "solid sphere\n";
    for (const st::Tri& t : m.triangles) {
      s += "facet normal 0 0 0\n outer loop\n";
      for (auto v : t) {
        s += "  vertex ";
        for (int k = 0; k < 3; ++k) {
          AppendG(s, m.positions[v][k]);
          s += k < 2 ? ' ' : '\n';
        }
      }
      s += " endloop\nendfacet\n";
    }
    return s + "endsolid sphere\n";
  }
  for (const auto& p : m.positions) {
    if (f == st::MeshFormat::kObj) s += "v ";
    for (int k = 0; k < 3; ++k) {
      AppendG(s, p[k]);
      s += k < 2 ? ' ' : '\n';
    }
  }
  for (const st::Tri& t : m.triangles) {
    const int base = f == st::MeshFormat::kObj ? 1 : 0;
    s += f == st::MeshFormat::kObj ? "f " : "3 ";
    s += std::to_string(t[0] + base) + " " + std::to_string(t[1] + base) + " " +
         std::to_string(t[2] + base) + "\n";
  }
  return s;
}

std::string BinaryPly() {
  const st::Mesh& m = Sphere();
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(m.triangle_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.positions) {
    float f[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    s.append(reinterpret_cast<const char*>(f), 12);
  }
  for (const st::Tri& t : m.triangles) {
    s += '\x03';
    s.append(reinterpret_cast<const char*>(t.data()), 12);
  }
  return s;
}

std::string BinaryStl() {
  const st::Mesh& m = Sphere();
  std::string s(80, ' ');
  auto n = static_cast<std::uint32_t>(m.triangle_count());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const st::Tri& t : m.triangles) {
    float r[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) r[3 + 3 * c + k] = static_cast<float>(m.positions[t[c]][k]);
    s.append(reinterpret_cast<const char*>(r), 48);
    s.append(2, '\0');
  }
  return s;
}

void Run(benchmark::State& state, const std::string& bytes, st::MeshFormat f) {
  for (auto _ : state) {
    st::Result<st::Mesh> r = st::ReadMeshFromMemory(bytes, f, "bench");
    if (!r.ok()) state.SkipWithError(r.status().message().c_str());
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
  state.counters["MB"] = static_cast<double>(bytes.size()) / 1e6;
}

void BM_ReadObj(benchmark::State& s) {
  static const std::string b = Text(st::MeshFormat::kObj);
  Run(s, b, st::MeshFormat::kObj);
}
void BM_ReadPlyAscii(benchmark::State& s) {
  static const std::string b = Text(st::MeshFormat::kPly);
  Run(s, b, st::MeshFormat::kPly);
}
void BM_ReadPlyBinary(benchmark::State& s) {
  static const std::string b = BinaryPly();
  Run(s, b, st::MeshFormat::kPly);
}
void BM_ReadOff(benchmark::State& s) {
  static const std::string b = Text(st::MeshFormat::kOff);
  Run(s, b, st::MeshFormat::kOff);
}
void BM_ReadStlAscii(benchmark::State& s) {
  static const std::string b = Text(st::MeshFormat::kStl);
  Run(s, b, st::MeshFormat::kStl);
}
void BM_ReadStlBinary(benchmark::State& s) {
  static const std::string b = BinaryStl();
  Run(s, b, st::MeshFormat::kStl);
}

BENCHMARK(BM_ReadObj)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadOff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadStlAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadStlBinary)->Unit(benchmark::kMillisecond);

// Per-call cost on a tiny file (what fuzz_<format> runs per input, and what a batch of many
// small meshes pays per mesh): read, statistics and repair of a 12-triangle cube.
void Tiny(benchmark::State& state, const std::string& bytes, st::MeshFormat f) {
  for (auto _ : state) {
    st::Result<st::Mesh> r = st::ReadMeshFromMemory(bytes, f, "tiny");
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      break;
    }
    benchmark::DoNotOptimize(st::ComputeMeshStats(*r));
    st::RepairReport report;
    benchmark::DoNotOptimize(st::RepairMesh(*r, "tiny", {}, &report));
  }
}
const std::string& TinyCube(bool obj) {
  static const std::string o = [] {
    std::string s;
    for (int i = 0; i < 8; ++i)
      s += "v " + std::to_string(i & 1) + " " + std::to_string((i >> 1) & 1) + " " +
           std::to_string(i >> 2) + "\n";
    for (const char* f : {"1 3 4", "1 4 2", "5 6 8", "5 8 7", "1 2 6", "1 6 5", "3 7 8", "3 8 4",
                          "1 5 7", "1 7 3", "2 4 8", "2 8 6"})
      s += std::string("f ") + f + "\n";
    return s;
  }();
  static const std::string p = [] {
    std::string s = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 12\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
    for (int i = 0; i < 8; ++i)
      s += std::to_string(i & 1) + " " + std::to_string((i >> 1) & 1) + " " +
           std::to_string(i >> 2) + "\n";
    for (const char* f : {"0 2 3", "0 3 1", "4 5 7", "4 7 6", "0 1 5", "0 5 4", "2 6 7", "2 7 3",
                          "0 4 6", "0 6 2", "1 3 7", "1 7 5"})
      s += std::string("3 ") + f + "\n";
    return s;
  }();
  return obj ? o : p;
}
void BM_TinyObj(benchmark::State& s) { Tiny(s, TinyCube(true), st::MeshFormat::kObj); }
void BM_TinyPly(benchmark::State& s) { Tiny(s, TinyCube(false), st::MeshFormat::kPly); }
BENCHMARK(BM_TinyObj)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TinyPly)->Unit(benchmark::kMicrosecond);

void InspectFile(benchmark::State& state, const std::string& path) {
  for (auto _ : state) {
    st::ReadInfo info;
    st::Result<st::Mesh> mesh = st::ReadMesh(path, {}, &info);
    if (!mesh.ok()) {
      state.SkipWithError(mesh.status().message().c_str());
      break;
    }
    st::MeshStats stats = st::ComputeMeshStats(*mesh);
    const st::WeldResult weld =
        st::WeldVertices(*mesh, st::WeldOptions{}, info.positions_distinct);
    if (weld.copies_joined) stats = st::ComputeMeshStats(*mesh);
    benchmark::DoNotOptimize(stats);
  }
  const auto bytes = std::filesystem::file_size(path);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

void LoadFile(benchmark::State& state, const std::string& path) {
  for (auto _ : state) {
    st::Result<st::LoadedMesh> m = st::LoadMesh(path);
    if (!m.ok()) {
      state.SkipWithError(m.status().message().c_str());
      break;
    }
    benchmark::DoNotOptimize(m);
  }
  const auto bytes = std::filesystem::file_size(path);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

// Takes --mesh-files=A,B,... out of argv and registers the per-file benchmarks.
void RegisterFileBenchmarks(int* argc, char** argv) {
  constexpr const char* kFlag = "--mesh-files=";
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    if (std::strncmp(argv[i], kFlag, std::strlen(kFlag)) != 0) {
      argv[out++] = argv[i];
      continue;
    }
    std::string list = argv[i] + std::strlen(kFlag);
    for (std::size_t b = 0; b <= list.size();) {
      std::size_t e = list.find(',', b);
      if (e == std::string::npos) e = list.size();
      const std::string path = list.substr(b, e - b);
      b = e + 1;
      if (path.empty()) continue;
      const std::string name = std::filesystem::path(path).filename().string();
      benchmark::RegisterBenchmark(("BM_InspectFile/" + name).c_str(), InspectFile, path)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("BM_LoadFile/" + name).c_str(), LoadFile, path)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  *argc = out;
}

}  // namespace

int main(int argc, char** argv) {
  RegisterFileBenchmarks(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
