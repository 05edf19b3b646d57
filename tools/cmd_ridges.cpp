// `stereotoon ridges MESH --eye X,Y,Z --csv OUT.csv [--ridge-threshold T] [--feature-size F]`:
// the raw apparent-ridge segments (before clustering and visibility) of interfaces.md
// "Ridges CSV"; docs/lines.md.
#include <array>
#include <charconv>
#include <string>

#include "cli.h"
#include "core/check_outputs.h"
#include "core/atomic_file.h"
#include "core/to_chars_g9.h"
#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "gltf/gltf_scene_mesh.h"
#include "mesh/load_mesh.h"

namespace st::cli {
namespace {

struct RidgesSettings {
  std::string input;
  std::string eye;
  std::string csv;
  double threshold = 0.1;
  double feature_size = 0;  // 0: rtsc's default
};

// %.9g, "-0" as "0" (core/to_chars_g9.h).
void AppendNumber(std::string& s, double x) {
  char buf[24];
  s.append(buf, ToCharsG9(buf, x));
}

std::string RidgesCsv(const ApparentRidges& r) {
  std::string s = "x0,y0,z0,x1,y1,z1,s0,s1\n";
  s.reserve(s.size() + r.segments.size() * 120);
  for (const RidgeSegment& g : r.segments) {
    const double v[8] = {g.p0.x(), g.p0.y(), g.p0.z(), g.p1.x(), g.p1.y(), g.p1.z(), g.s0, g.s1};
    for (int i = 0; i < 8; ++i) {
      if (i) s += ',';
      AppendNumber(s, v[i]);
    }
    s += '\n';
  }
  return s;
}

int RunRidges(const RidgesSettings& s, const Io& io) {
  if (Status st = CheckOutputsAgainstInputs({{"input", s.input}}, {{"--csv", s.csv}}); !st.ok())
    return io.Fail(st);
  double eye[3];
  if (!ParseVec3(s.eye, eye))
    return io.Fail({Code::kUsage, "--eye must be X,Y,Z (three numbers), got '" + s.eye + "'"});
  if (!(s.threshold >= 0))
    return io.Fail({Code::kUsage, "--ridge-threshold must be >= 0, got " + std::to_string(s.threshold)});
  if (!(s.feature_size >= 0))
    return io.Fail(
        {Code::kUsage, "--feature-size must be > 0 (or omitted for the rtsc default), got " +
                           std::to_string(s.feature_size)});
  Result<LoadedInput> in = LoadInput(s.input);  // mesh file or glTF scene (welded)
  if (!in.ok()) return io.Fail(in.status());
  const LoadedMesh* loaded = &in->loaded;
  for (const auto& r : loaded->repair.repairs) io.Info(s.input + ": repaired: " + r);
  const Mesh& mesh = loaded->mesh;
  if (mesh.triangle_count() == 0)
    return io.Fail(InvalidInput(s.input + ": the mesh has no triangles; nothing to draw"));
  const CurvatureField curv = ComputeCurvature(mesh);
  RidgeOptions ro;
  ro.threshold = s.threshold;
  ro.feature_size = s.feature_size;
  const ApparentRidges r =
      FindApparentRidges(mesh, curv, Eigen::Vector3d(eye[0], eye[1], eye[2]), ro);
  Status w = WriteFileAtomic(s.csv, RidgesCsv(r));
  if (!w.ok()) return io.Fail(w);
  io.Verbose("feature_size " + std::to_string(r.feature_size) +
             ", T = threshold / feature_size² = " + std::to_string(r.T));
  io.Info("wrote " + s.csv + " (" + std::to_string(r.segments.size()) + " segments)");
  return 0;
}

Registrar reg_ridges(
    "ridges", "apparent-ridge segments seen from an eye position (CSV)", 30,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<RidgesSettings>();
      sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL) or glTF (.gltf/.glb)")->required();
      sub.add_option("--eye", s->eye, "center-eye position X,Y,Z (world units)")->required();
      sub.add_option("--csv", s->csv, "output CSV (interfaces.md \"Ridges CSV\")")->required();
      // --ridge-threshold as in bake and lines; --threshold is this command's name for it in
      // interfaces.md (ridges has no toon threshold), kept.
      sub.add_option("--ridge-threshold,--threshold", s->threshold,
                     "apparent-ridge threshold (rtsc units), divided by feature_size² (default 0.1)");
      sub.add_option("--feature-size", s->feature_size,
                     "feature size in world units (default: rtsc's estimate)");
      AddCommonOptions(sub, common, true);
      return [s](const Io& io) { return RunRidges(*s, io); };
    });

}  // namespace
}  // namespace st::cli
