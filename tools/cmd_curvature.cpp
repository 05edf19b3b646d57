// `stereotoon curvature MESH --csv OUT.csv [--smooth-iterations N] [--subdivide N]
// [--areas trimesh2|meyer] [--strict]`:
// the per-vertex curvature dump of interfaces.md ("Curvature CSV"); docs/curvature.md.
#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cli.h"
#include "core/atomic_file.h"
#include "core/check_outputs.h"
#include "core/to_chars_g9.h"
#include "curvature/curvature.h"
#include "gltf/gltf_scene_mesh.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"

namespace st::cli {
namespace {

struct CurvatureSettings {
  std::string input;
  std::string csv;
  int smooth_iterations = 1;
  int subdivide = 0;
  std::string areas = "trimesh2";
  bool strict = false;
};

// Rows: without --subdivide, one per vertex record of the input file (vertices appended by
// the repair are not rows); with --subdivide N, one per vertex of the subdivided mesh, the
// input's vertices first (docs/curvature.md).
// Row v holds vertex rep[v]'s values (welded copies repeat their welded vertex: docs/input.md
// "Seams"); numbers are %.9g with "-0" as "0" (core/to_chars_g9.h).
// Rows [b, e) appended to s, written through a pointer into room made ahead (a row is at most
// kMaxRow characters: the index and 18 numbers of at most 24 each, ToCharsG9's room).
void AppendCsvRows(const CurvatureField& c, std::size_t b, std::size_t e,
                   const std::vector<std::uint32_t>& rep, std::string& s) {
  constexpr std::size_t kMaxRow = 20 + 18 * (1 + 24) + 1;
  constexpr std::size_t kTypicalRow = 240;  // 226 on average on Spot ×2
  std::size_t n = s.size();
  s.resize(n + (e - b) * kTypicalRow + kMaxRow);
  for (std::size_t v = b; v < e; ++v) {
    if (s.size() - n < kMaxRow) s.resize(2 * s.size() + kMaxRow);
    char* const row = s.data() + n;
    char* p = std::to_chars(row, row + 20, v).ptr;
    const std::size_t u = v < rep.size() ? rep[v] : v;
    auto num = [&p](double x) {
      *p++ = ',';
      p = ToCharsG9(p, x);
    };
    for (int i = 0; i < 3; ++i) num(c.normal[u][i]);
    num(c.k1[u]);
    num(c.k2[u]);
    for (int i = 0; i < 3; ++i) num(c.d1[u][i]);
    for (int i = 0; i < 3; ++i) num(c.d2[u][i]);
    for (int i = 0; i < 4; ++i) num(c.dcurv[u][i]);
    num(c.area[u]);
    num(c.K[u]);
    num(c.K_smooth[u]);
    *p++ = '\n';
    n += static_cast<std::size_t>(p - row);
  }
  s.resize(n);
}

// Formatting the numbers is most of the command's time on large meshes: blocks of rows are
// formatted in parallel and appended to the output in row order as they are done (an
// ordered loop: one thread writes block i while the others format later blocks), so the
// write overlaps the formatting and at most a few blocks are held in memory. The same bytes
// for any thread count: the header, then the blocks in row order.
Status WriteCurvatureCsv(const std::string& path, const CurvatureField& c, std::size_t rows,
                         const std::vector<std::uint32_t>& rep) {
  Result<AtomicFileWriter> w = AtomicFileWriter::Open(path);
  if (!w.ok()) return w.status();
  Status status =
      w->Append("i,nx,ny,nz,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,dc0,dc1,dc2,dc3,area,K,K_smooth\n");
  std::atomic<bool> failed = !status.ok();  // read outside the ordered part; `status` only inside
  constexpr std::size_t kBlock = 8192;
  const std::size_t blocks = (rows + kBlock - 1) / kBlock;
#pragma omp parallel for ordered schedule(dynamic, 1)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(blocks); ++i) {
    const std::size_t b = static_cast<std::size_t>(i) * kBlock;
    std::string part;
    if (!failed.load(std::memory_order_relaxed))
      AppendCsvRows(c, b, std::min(rows, b + kBlock), rep, part);
#pragma omp ordered
    if (status.ok()) {
      status = w->Append(part);
      if (!status.ok()) failed.store(true, std::memory_order_relaxed);
    }
  }
  if (!status.ok()) return status;  // the writer removes its temporary file
  return w->Commit();
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

int RunCurvature(const CurvatureSettings& s, const Io& io) {
  if (Status st = CheckOutputsAgainstInputs({{"input", s.input}}, {{"--csv", s.csv}}); !st.ok())
    return io.Fail(st);
  using Clock = std::chrono::steady_clock;
  if (s.smooth_iterations < 0)
    return io.Fail({Code::kUsage, "--smooth-iterations must be >= 0, got " +
                                      std::to_string(s.smooth_iterations)});
  if (s.subdivide < 0 || s.subdivide > 6)
    return io.Fail({Code::kUsage,
                    "--subdivide must be in 0..6 (each step multiplies the "
                    "triangles by 4), got " +
                        std::to_string(s.subdivide)});
  CurvatureOptions co;
  co.smooth_iterations = s.smooth_iterations;
  if (!ParseCornerAreas(s.areas, co.areas))
    return io.Fail({Code::kUsage, "--areas must be trimesh2 or meyer, got '" + s.areas + "'"});
  const auto t0 = Clock::now();
  LoadOptions lo;
  lo.repair.strict = s.strict;
  Result<LoadedInput> in = LoadInput(s.input, lo);
  if (!in.ok()) return io.Fail(in.status());
  LoadedMesh* loaded = &in->loaded;
  for (const auto& r : loaded->repair.repairs) io.Info(s.input + ": repaired: " + r);
  const auto t1 = Clock::now();
  Mesh subdivided;
  const Mesh* mesh = &loaded->mesh;
  if (s.subdivide > 0) {
    subdivided = SubdivideLoop(loaded->mesh, s.subdivide);
    mesh = &subdivided;
  }
  const auto t2 = Clock::now();
  const CurvatureField c = ComputeCurvature(*mesh, co);
  const auto t3 = Clock::now();
  const std::size_t rows = s.subdivide > 0 ? mesh->vertex_count() : loaded->input_vertices;
  if (Status w = WriteCurvatureCsv(s.csv, c, rows, loaded->weld.representative); !w.ok())
    return io.Fail(w);
  const auto t4 = Clock::now();
  const auto& R = c.report;
  io.Verbose(s.input + ": " + std::to_string(mesh->vertex_count()) + " vertices, " +
             std::to_string(mesh->triangle_count()) + " triangles" +
             (s.subdivide > 0 ? " after " + std::to_string(s.subdivide) + " Loop steps" : "") +
             "; normals " + (R.normals_from_mesh ? "from the file" : "computed (Max weights)"));
  io.Verbose("curvature: " + std::to_string(R.unreferenced_vertices) + " unreferenced, " +
             std::to_string(R.boundary_vertices) + " boundary vertices, " +
             std::to_string(R.faces_skipped) + " ill-conditioned faces skipped, " +
             std::to_string(R.vertices_without_fit) + " vertices without a fit, " +
             std::to_string(R.values_sanitized) + " non-finite values zeroed");
  io.Verbose("timings_s: load " + std::to_string(Seconds(t0, t1)) + ", subdivide " +
             std::to_string(Seconds(t1, t2)) + ", curvature " + std::to_string(Seconds(t2, t3)) +
             ", write " + std::to_string(Seconds(t3, t4)));
  if (R.values_sanitized > 0)
    io.Warn(s.input + ": " + std::to_string(R.values_sanitized) +
            " non-finite curvature values were replaced by 0");
  io.Info("wrote " + s.csv + " (" + std::to_string(rows) + " rows)");
  return 0;
}

Registrar reg_curvature("curvature", "per-vertex curvature dump (CSV)", 20,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<CurvatureSettings>();
                sub.add_option("MESH", s->input,
                               "input mesh (OBJ/PLY/OFF/STL) or glTF (.gltf/.glb)")
                    ->required();
                sub.add_option("--csv", s->csv, "output CSV (interfaces.md)")->required();
                sub.add_option("--smooth-iterations", s->smooth_iterations,
                               "passes of area-weighted one-ring smoothing of K (default 1)");
                sub.add_option("--subdivide", s->subdivide,
                               "Loop subdivision steps before processing (default 0); rows "
                               "are then the subdivided mesh's vertices, input's first");
                sub.add_option("--areas", s->areas,
                               "vertex weights: trimesh2 (default, Rusinkiewicz's corner "
                               "areas) or meyer (mixed areas); docs/curvature.md");
                sub.add_flag("--strict", s->strict,
                             "refuse meshes that need repair instead of repairing them");
                AddCommonOptions(sub, common, true);
                return [s](const Io& io) { return RunCurvature(*s, io); };
              });

}  // namespace
}  // namespace st::cli
