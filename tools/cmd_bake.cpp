// `stereotoon bake MESH... -o OUT.glb [--drc OUT.drc] [--views V.json] [--report R.json] ...`
// The whole pipeline (interfaces.md; issues 8 and 10): analysis (lib/pipeline) → the baked
// asset → .glb (Draco by default) and optionally .drc. Several inputs go to --out-dir
// (DIR/<stem>.glb), -j N runs N of them at once in child processes; --depfile, --cache.
// File format: docs/format.md. Batch behaviour: docs/pipeline.md.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>

#include "analysis_cli.h"
#include "bake/write_baked.h"
#include "cli.h"
#include "core/atomic_file.h"
#include "core/parallel.h"
#include "gltf/read_gltf.h"
#include "gltf/write_enriched_gltf.h"
#include "pipeline/analysis_report.h"
#include "pipeline/bake_analysis.h"
#include "stereotoon/version.h"

namespace st::cli {
namespace {

namespace fs = std::filesystem;

struct BakeSettings {
  std::vector<std::string> inputs;
  std::string output;      // .glb (one input)
  std::string drc;         // optional .drc (one input)
  std::string out_dir;     // several inputs
  bool write_drc = false;  // with --out-dir: also DIR/<stem>.drc
  std::string report;
  std::string depfile;
  std::string cache;
  int jobs = 1;
  bool fail_fast = false;
  bool timings = true;  // --no-timings: reports without wall-clock times (reproducible bytes)
  AnalysisSettings analysis;
  BakeWriteOptions write;
};

struct Job {
  std::string input, glb, drc;
};

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Two independent 64-bit FNV-1a variants: a 128-bit content key (no crypto needed: the
// cache is a build cache, not a security boundary).
struct Hasher {
  std::uint64_t a = 1469598103934665603ull, b = 0x84222325cbf29ce4ull;
  void Add(std::string_view s) {
    for (unsigned char c : s) {
      a = (a ^ c) * 1099511628211ull;
      b = (b ^ static_cast<unsigned char>(c + 0x5b)) * 0x100000001b3ull;
      b ^= b >> 29;
    }
    Add8(s.size());
  }
  void Add8(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      a = (a ^ ((v >> (8 * i)) & 0xff)) * 1099511628211ull;
      b = (b ^ ((v >> (8 * i)) & 0xff)) * 0x100000001b3ull;
    }
  }
  std::string Hex() const {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(a),
                  static_cast<unsigned long long>(b));
    return buf;
  }
};

std::string EscapeDep(const std::string& p) {
  std::string r;
  for (char c : p) {
    if (c == ' ' || c == '#' || c == '\\') r += '\\';
    if (c == '$') r += '$';
    r += c;
  }
  return r;
}

std::string SelfPath() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("stereotoon") : p.string();
}

// The options that change the output, in a canonical text (for the cache key).
std::string OptionsKey(const BakeSettings& s) {
  const AnalysisSettings& a = s.analysis;
  std::ostringstream k;
  k << a.size << '|' << a.ratio << '|' << a.weight << '|' << a.solver << '|' << a.objective << '|'
    << a.objective_weight << '|' << a.objective_size << '|' << a.objective_evaluations << '|'
    << a.threshold << '|' << a.aggressiveness << '|' << a.subdivide << '|' << a.smooth_iterations
    << '|' << a.strict << '|' << a.no_weld << '|' << a.weld_tolerance << '|' << a.coherent << '|' << a.seed << '|' << a.prior_weight << '|'
    << a.last << '|' << a.depth_threshold << '|' << a.min_segment_pixels << '|' << a.depth_only
    << '|' << a.no_offsets << '|' << a.offset_target << '|' << a.offset_method << '|'
    << a.offset_smoothing << '|' << a.ridge_threshold << '|' << a.feature_size << '|'
    << a.adaptive_strength << '|' << a.min_stroke_vertices << '|' << s.write.draco << '|'
    << s.write.lossless << '|' << s.write.draco_speed << '|' << !s.drc.empty() << s.write_drc;
  return k.str();
}

// Removes the wall-clock measurements from a report entry (timings_s, the objective search's
// time_*), leaving bytes that depend only on the inputs and options (build caches, Bazel).
void StripTimings(nlohmann::json* j) {
  if (j->is_object())
    for (const char* k : {"timings_s", "time_search", "time_check"}) j->erase(k);
  if (j->is_structured())
    for (auto it = j->begin(); it != j->end(); ++it) StripTimings(&it.value());
}

// Bakes one input; fills `report` (the input's entry). Returns an exit code.
int BakeOne(const BakeSettings& s, const AnalysisOptions& o, const Job& job, const Io& io,
            nlohmann::json* report, const std::string& counter = "") {
  const auto t0 = std::chrono::steady_clock::now();
  std::string cache_key;
  fs::path cache_glb, cache_drc, cache_report;
  if (!s.cache.empty()) {
    Result<std::string> mesh_bytes = ReadFileBytes(job.input);
    if (!mesh_bytes.ok()) return io.Fail(mesh_bytes.status());
    Hasher h;
    h.Add(*mesh_bytes);
    if (IsGltfPath(job.input)) {
      // A .gltf's buffers and images are part of the input.
      Result<std::vector<fs::path>> files = GltfReferencedFiles(job.input);
      if (!files.ok()) return io.Fail(files.status());
      for (const fs::path& f : *files) {
        Result<std::string> fb = ReadFileBytes(f);
        if (!fb.ok()) return io.Fail(fb.status());
        h.Add(*fb);
      }
    }
    if (!s.analysis.views.empty()) {
      Result<std::string> vb = ReadFileBytes(s.analysis.views);
      if (!vb.ok()) return io.Fail(vb.status());
      h.Add(*vb);
    }
    h.Add(OptionsKey(s));
    h.Add(kVersion);
    h.Add8(kBakedFormatVersion);
    cache_key = h.Hex();
    const fs::path dir = fs::path(s.cache) / cache_key.substr(0, 2);
    cache_glb = dir / (cache_key + ".glb");
    cache_drc = dir / (cache_key + ".drc");
    cache_report = dir / (cache_key + ".json");
    std::error_code ec;
    if (fs::exists(cache_glb, ec) && fs::exists(cache_report, ec) &&
        (job.drc.empty() || fs::exists(cache_drc, ec))) {
      Result<std::string> g = ReadFileBytes(cache_glb);
      Result<std::string> r = ReadFileBytes(cache_report);
      Result<std::string> d =
          job.drc.empty() ? Result<std::string>(std::string()) : ReadFileBytes(cache_drc);
      if (g.ok() && r.ok() && d.ok()) {
        if (!job.drc.empty())
          if (Status w = WriteFileAtomic(job.drc, *d); !w.ok()) return io.Fail(w);
        if (Status w = WriteFileAtomic(job.glb, *g); !w.ok()) return io.Fail(w);
        *report = nlohmann::json::parse(*r, nullptr, false);
        if (report->is_discarded()) *report = nlohmann::json::object();
        (*report)["path"] = job.input;
        (*report)["output"] = job.glb;
        (*report)["cache"] = "hit";
        if (!s.timings) StripTimings(report);
        io.Info(job.input + ": cache hit -> " + job.glb);
        return 0;
      }
    }
  }

  ProgressFn progress;
  if (io.verbosity >= 1 && io.err_is_tty && s.jobs == 1) {
    // One status line on a TTY, rewritten per stage: "[2/5] spot.obj: light (keyframe 1)".
    progress = [&](const std::string& stage, int k) {
      io.err << "\r\033[K" << counter << fs::path(job.input).filename().string() << ": " << stage
             << (k >= 0 ? " (keyframe " + std::to_string(k) + ")" : "") << std::flush;
    };
  }
  Result<MeshAnalysis> a = AnalyzeMesh(job.input, s.analysis.views, o, -1, progress);
  if (progress) io.err << "\r\033[K" << std::flush;
  if (!a.ok()) return io.Fail(a.status());
  for (const auto& r : a->loaded.repair.repairs) io.Info(job.input + ": repaired: " + r);
  for (const auto& w : a->views.warnings) io.Warn(w);

  const auto te = std::chrono::steady_clock::now();
  const BakedAsset asset = BakedAssetFromAnalysis(*a, o);
  // Encode everything in memory first, so that a failure writes nothing.
  // glTF input: the input document enriched (lib/gltf); mesh files: the baked asset.
  EnrichedWriteOptions enriched;
  enriched.bake = s.write;
  Result<std::vector<std::uint8_t>> glb =
      a->gltf ? EncodeEnrichedGlb(*a->gltf, a->gltf_ranges, a->loaded.weld.representative, asset,
                                  enriched)
              : EncodeGlb(asset, s.write);
  if (!glb.ok()) return io.Fail(glb.status());
  Result<std::vector<std::uint8_t>> drc = std::vector<std::uint8_t>{};
  if (!job.drc.empty()) {
    drc = EncodeDrc(asset, s.write);
    if (!drc.ok()) return io.Fail(drc.status());
  }
  const double encode_s = Since(te);
  if (!job.drc.empty())
    if (Status w = WriteFileAtomic(job.drc, *drc); !w.ok()) return io.Fail(w);
  if (Status w = WriteFileAtomic(job.glb, *glb); !w.ok()) {
    // Both or neither: no .drc of a bake whose .glb failed.
    if (!job.drc.empty()) {
      std::error_code ec;
      fs::remove(job.drc, ec);
    }
    return io.Fail(w);
  }
  *report = InputReportJson(*a, o, job.input, job.glb, encode_s, Since(t0));
  if (!s.timings) StripTimings(report);
  const StageTimings& t = a->timings;
  char line[512];
  std::snprintf(line, sizeof line,
                "timings_s: load %.3f, curvature %.3f, gbuffer %.3f, segments %.3f, light %.3f, "
                "offsets %.3f, depth %.3f, lines %.3f, encode %.3f, total %.3f",
                t.load, t.curvature, t.gbuffer, t.segments, t.light, t.offsets, t.depth, t.lines,
                encode_s, Since(t0));
  io.Verbose(job.input + ": " + line);
  for (std::size_t k = 0; k < a->keyframes.size(); ++k) {
    const KeyframeAnalysis& ka = a->keyframes[k];
    std::snprintf(line, sizeof line,
                  "keyframe %zu: %zu segments, in range %.2f -> %.2f (light) -> %.2f (offsets, "
                  "%.2f of reachable); "
                  "depth MSE harmonic %.5f -> %.5f -> %.5f; %zu strokes, %zu contour segments",
                  k, ka.segments.count(), ka.light.in_range_initial, ka.light.in_range,
                  ka.offsets.ratio_offsets_default.empty() ? ka.light.in_range
                                                           : ka.offsets.in_range_offsets_default,
                  ka.offsets.ratio_offsets_default.empty() ? ka.light.in_range
                                                           : ka.offsets.in_range_offsets_reachable,
                  ka.depth_initial.mse_harmonic, ka.depth_light.mse_harmonic,
                  ka.depth_offsets.mse_harmonic, ka.strokes.strokes.size(),
                  ka.contours.contours.size());
    io.Verbose(line);
  }
  io.Info(
      "wrote " + job.glb + " (" + std::to_string(glb->size()) + " bytes" +
      (s.write.draco ? ", Draco" : ", uncompressed") + ")" +
      (job.drc.empty() ? "" : " and " + job.drc + " (" + std::to_string(drc->size()) + " bytes)"));

  if (!s.cache.empty()) {
    // Store: atomic renames, so concurrent bakes of the same key are safe (last one wins
    // with identical bytes).
    std::error_code ec;
    fs::create_directories(cache_glb.parent_path(), ec);
    nlohmann::json cached = *report;
    cached.erase("timings_s");
    bool ok =
        WriteFileAtomic(cache_glb, std::span<const std::uint8_t>(*glb)).ok() &&
        (job.drc.empty() || WriteFileAtomic(cache_drc, std::span<const std::uint8_t>(*drc)).ok()) &&
        WriteFileAtomic(cache_report, cached.dump() + "\n").ok();
    if (!ok) io.Warn("could not store the result in the cache " + s.cache + " (continuing)");
    (*report)["cache"] = "miss";
  }

  if (!s.depfile.empty()) {
    // Makefile syntax: every file this bake read, including the tool itself.
    std::string dep = EscapeDep(job.glb) + ":";
    dep += " " + EscapeDep(fs::absolute(job.input).string());
    if (a->gltf)
      for (const fs::path& f : a->gltf->referenced_files)
        dep += " " + EscapeDep(fs::absolute(f).string());
    if (!s.analysis.views.empty()) dep += " " + EscapeDep(fs::absolute(s.analysis.views).string());
    dep += " " + EscapeDep(SelfPath()) + "\n";
    if (Status w = WriteFileAtomic(s.depfile, dep); !w.ok()) return io.Fail(w);
  }
  return 0;
}

int RunBake(BakeSettings s, const Io& io) {
  AnalysisOptions o;
  if (Status st = ToAnalysisOptions(s.analysis, &o); !st.ok()) return io.Fail(st);
  if (s.inputs.empty()) return io.Fail({Code::kUsage, "no input mesh given"});
  if (s.jobs < 1) return io.Fail({Code::kUsage, "-j must be >= 1"});
  // Inputs: files, or directories (every mesh inside, sorted by name).
  std::vector<std::string> inputs;
  for (const auto& in : s.inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() &&
            (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".OBJ" ||
             ext == ".PLY" || ext == ".OFF" || ext == ".STL" || IsGltfPath(e.path())))
          found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else {
      inputs.push_back(in);
    }
  }
  s.inputs = inputs;
  if (s.inputs.empty()) return io.Fail(InvalidInput("no mesh files found in the given folder(s)"));
  std::vector<Job> jobs;
  if (s.inputs.size() == 1 && s.out_dir.empty()) {
    if (s.output.empty())
      return io.Fail({Code::kUsage, "-o OUT.glb (or --out-dir DIR) is required"});
    jobs.push_back({s.inputs[0], s.output, s.drc});
  } else {
    if (s.out_dir.empty())
      return io.Fail({Code::kUsage, "several inputs need --out-dir DIR (outputs DIR/<stem>.glb)"});
    if (!s.output.empty() || !s.drc.empty())
      return io.Fail({Code::kUsage, "-o/--drc name one output: with --out-dir use --write-drc"});
    if (!s.depfile.empty() && s.inputs.size() > 1)
      return io.Fail({Code::kUsage, "--depfile describes one output: bake one input per command"});
    std::error_code ec;
    fs::create_directories(s.out_dir, ec);
    for (const auto& in : s.inputs) {
      const std::string stem = fs::path(in).stem().string();
      Job j{in, (fs::path(s.out_dir) / (stem + ".glb")).string(), ""};
      if (s.write_drc) j.drc = (fs::path(s.out_dir) / (stem + ".drc")).string();
      jobs.push_back(j);
    }
  }

  std::vector<nlohmann::json> entries(jobs.size());
  std::vector<int> codes(jobs.size(), 0);
  if (s.jobs == 1 || jobs.size() == 1) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const std::string counter =
          jobs.size() > 1 ? "[" + std::to_string(i + 1) + "/" + std::to_string(jobs.size()) + "] "
                          : "";
      codes[i] = BakeOne(s, o, jobs[i], io, &entries[i], counter);
      if (codes[i] != 0) {
        entries[i] = {{"path", jobs[i].input}, {"output", jobs[i].glb}, {"error", codes[i]}};
        if (s.fail_fast) break;
      }
    }
  } else {
    // Child processes (fork): each bakes one input with threads/jobs threads and writes its
    // report entry to a temporary file; stderr is shared (messages carry the input path).
    const int threads = std::max(1, ThreadCount() / s.jobs);
    const fs::path tmp =
        fs::temp_directory_path() / ("stereotoon-bake-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    std::size_t next = 0, running = 0;
    std::vector<pid_t> pids(jobs.size(), -1);
    bool stop = false;
    auto reap = [&]() {
      int status = 0;
      const pid_t p = ::wait(&status);
      if (p <= 0) return;
      for (std::size_t i = 0; i < jobs.size(); ++i)
        if (pids[i] == p) {
          codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : static_cast<int>(Code::kProcessing);
          if (codes[i] != 0 && s.fail_fast) stop = true;
        }
      --running;
    };
    io.err << std::flush;
    io.out << std::flush;
    while (next < jobs.size() || running > 0) {
      if (next < jobs.size() && running < static_cast<std::size_t>(s.jobs) && !stop) {
        const std::size_t i = next++;
        const pid_t p = ::fork();
        if (p == 0) {
          SetThreadCount(threads);
          nlohmann::json e;
          int c = BakeOne(s, o, jobs[i], io, &e);
          if (c == 0) {
            std::ofstream(tmp / (std::to_string(i) + ".json")) << e.dump();
          }
          io.err << std::flush;
          std::_Exit(c);
        }
        if (p < 0) {
          codes[i] = static_cast<int>(Code::kProcessing);
          io.err << "error: " << jobs[i].input << ": cannot start a job process\n";
          continue;
        }
        pids[i] = p;
        ++running;
      } else if (running > 0) {
        reap();
      } else {
        break;
      }
    }
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (codes[i] == 0 && pids[i] > 0) {
        std::ifstream in(tmp / (std::to_string(i) + ".json"));
        std::stringstream ss;
        ss << in.rdbuf();
        entries[i] = nlohmann::json::parse(ss.str(), nullptr, false);
      } else {
        entries[i] = {{"path", jobs[i].input},
                      {"output", jobs[i].glb},
                      {"error", pids[i] > 0 ? codes[i] : -1}};
        if (pids[i] < 0 && codes[i] == 0) codes[i] = static_cast<int>(Code::kProcessing);
      }
    }
    std::error_code ec;
    fs::remove_all(tmp, ec);
  }

  int failed = 0, worst = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (codes[i] != 0) {
      ++failed;
      worst = std::max(worst, codes[i]);
    }
  if (!s.report.empty()) {
    nlohmann::json report = {{"version", kVersion}, {"inputs", nlohmann::json::array()}};
    for (auto& e : entries)
      if (!e.is_null()) report["inputs"].push_back(std::move(e));
    if (Status w = WriteFileAtomic(s.report, report.dump(2) + "\n"); !w.ok()) return io.Fail(w);
  }
  if (jobs.size() > 1)
    io.Info("bake: " + std::to_string(jobs.size() - failed) + " of " + std::to_string(jobs.size()) +
            " inputs baked" + (failed ? ", " + std::to_string(failed) + " failed" : ""));
  return failed ? (jobs.size() == 1 ? worst : static_cast<int>(Code::kProcessing)) : 0;
}

Registrar reg(
    "bake", "the whole pipeline; writes the enriched compressed mesh (.glb/.drc)", 60,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<BakeSettings>();
      sub.add_option("MESH", s->inputs, "input meshes (OBJ/PLY/OFF/STL, glTF .gltf/.glb) or folders")->required();
      sub.add_option("-o,--output", s->output, "output .glb (one input)");
      sub.add_option("--drc", s->drc, "also write the Draco bitstream (.drc)");
      sub.add_option("--out-dir", s->out_dir, "output folder: DIR/<stem>.glb per input");
      sub.add_flag("--write-drc", s->write_drc, "with --out-dir: also DIR/<stem>.drc");
      sub.add_option("--report", s->report, "the bake report (JSON, interfaces.md)");
      sub.add_option("--depfile", s->depfile,
                     "Makefile-style depfile of the output (Ninja/Make/CMake DEPFILE)");
      sub.add_option("--cache", s->cache,
                     "content-addressed cache folder (inputs, options, versions)");
      sub.add_option("-j,--jobs", s->jobs, "inputs baked at once (child processes)")
          ->capture_default_str();
      sub.add_flag("--fail-fast", s->fail_fast, "stop at the first input that fails");
      sub.add_flag("!--no-timings", s->timings,
                   "report without wall-clock timings (same bytes on every run; build caches)");
      AddAnalysisOptions(sub, s->analysis);
      sub.add_flag("!--no-draco", s->write.draco,
                   "write the .glb uncompressed (same asset, for validators)");
      sub.add_flag("--lossless", s->write.lossless,
                   "store every attribute unquantized (larger file)");
      sub.add_option("--draco-speed", s->write.draco_speed,
                     "Draco speed 0 (smallest) .. 10 (fastest)")
          ->capture_default_str();
      AddCommonOptions(sub, common, true);
      return [s](const Io& io) { return RunBake(*s, io); };
    });

}  // namespace
}  // namespace st::cli
