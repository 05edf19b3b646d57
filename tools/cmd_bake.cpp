// `stereotoon bake MESH... -o OUT.glb [--drc OUT.drc] [--views V.json] [--report R.json] ...`
// The whole pipeline (interfaces.md; docs/pipeline.md): parses the command line into
// BakeBatchSettings and calls RunBakeBatch (lib/pipeline/bake_batch.h), which plans the outputs
// (collisions and outputs over inputs refused before any work), analyses, encodes, writes
// atomically, runs -j N inputs at once, serves and fills --cache, and writes the report.
#include <filesystem>
#include <string>
#include <system_error>

#include "analysis_cli.h"
#include "cli.h"
#include "pipeline/bake_batch.h"
#include "pipeline/plan_bake_jobs.h"

namespace st::cli {
namespace {

namespace fs = std::filesystem;

struct BakeCliSettings {
  std::vector<std::string> inputs;
  std::string output, drc, out_dir, report, depfile, cache;
  std::uint64_t cache_max_bytes = 0;
  bool write_drc = false, keep_tree = false, fail_fast = false, print_cache_key = false;
  bool timings = true;  // --no-timings
  int jobs = 1;
  AnalysisSettings analysis;
  BakeWriteOptions write;
};

// Options that cannot change the bytes of an output, left out of the cache key: where things
// go (outputs, report, depfile, cache), how fast (threads, jobs), what is said, the input
// budget (a bake that exceeds it fails and is not cached), the report's timings (cached
// entries never hold them), and the views file and inputs, whose contents are hashed instead
// of their names. Every other option is in the key.
const std::vector<std::string> kNotInCacheKey = {
    "output",     "drc",       "out-dir",   "write-drc",       "keep-tree",
    "report",     "depfile",   "cache",     "cache-max-bytes", "cache-key",
    "jobs",       "fail-fast", "threads",   "verbose",         "quiet",
    "max-triangles", "views",     "no-timings"};

std::string SelfPath() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("stereotoon") : p.string();
}

int RunBake(const BakeCliSettings& c, const CLI::App& sub, const Io& io) {
  BakeBatchSettings s;
  if (Status st = ToAnalysisOptions(c.analysis, &s.analysis); !st.ok()) return io.Fail(st);
  s.inputs.assign(c.inputs.begin(), c.inputs.end());
  s.output = c.output;
  s.drc = c.drc;
  s.out_dir = c.out_dir;
  s.write_drc = c.write_drc;
  s.keep_tree = c.keep_tree;
  s.views = c.analysis.views;
  s.report = c.report;
  s.depfile = c.depfile;
  s.cache = c.cache;
  s.cache_max_bytes = c.cache_max_bytes;
  s.jobs = c.jobs;
  s.fail_fast = c.fail_fast;
  s.timings = c.timings;
  s.write = c.write;
  s.settings_key = SerializeOptions(sub, kNotInCacheKey);
  s.tool = SelfPath();
  if (c.cache_max_bytes > 0 && c.cache.empty())
    return io.Fail({Code::kUsage, "--cache-max-bytes caps a cache: give --cache DIR"});

  if (c.print_cache_key) {  // the key an asset cache (DDC) can share with --cache
    Result<std::vector<BakeJob>> jobs = PlanBakeJobs(s);
    if (!jobs.ok()) return io.Fail(jobs.status());
    for (const BakeJob& j : *jobs) {
      Result<std::string> key = BakeJobCacheKey(s, j);
      if (!key.ok()) return io.Fail(key.status());
      io.out << *key << "  " << j.input.string() << "\n";
    }
    return 0;
  }

  BakeMessages m;
  m.info = [&io](const std::string& t) { io.Info(t); };
  m.verbose = [&io](const std::string& t) { io.Verbose(t); };
  m.warn = [&io](const std::string& t) { io.Warn(t); };
  m.error = [&io](const Status& st) { io.Fail(st); };
  if (io.verbosity >= 1 && io.err_is_tty && c.jobs == 1) {
    // One status line on a TTY, rewritten per stage: "[2/5] spot.obj: light (keyframe 1)".
    m.progress = [&io](const std::string& label, const std::string& stage, int k) {
      io.err << "\r\033[K" << label << ": " << stage
             << (k >= 0 ? " (keyframe " + std::to_string(k) + ")" : "") << std::flush;
    };
    m.progress_done = [&io]() { io.err << "\r\033[K" << std::flush; };
  }
  io.err << std::flush;
  io.out << std::flush;
  Result<BakeBatchResult> r = RunBakeBatch(s, m);
  if (!r.ok()) return io.Fail(r.status());
  return r->exit_code;
}

Registrar reg_bake(
    "bake", "the whole pipeline; writes the enriched compressed mesh (.glb/.drc)", 60,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<BakeCliSettings>();
      sub.add_option("MESH", s->inputs, "input meshes (OBJ/PLY/OFF/STL, glTF .gltf/.glb) or folders")->required();
      sub.add_option("-o,--output", s->output, "output .glb (one input)");
      sub.add_option("--drc", s->drc, "also write the Draco bitstream (.drc)");
      sub.add_option("--out-dir", s->out_dir, "output folder: DIR/<stem>.glb per input");
      sub.add_flag("--write-drc", s->write_drc, "with --out-dir: also DIR/<stem>.drc");
      sub.add_flag("--keep-tree", s->keep_tree,
                   "with --out-dir: keep each input's folder relative to the deepest folder "
                   "holding every input (a/m.obj -> DIR/a/m.glb), so equal names do not collide");
      sub.add_option("--report", s->report, "the bake report (JSON, interfaces.md)");
      sub.add_option("--depfile", s->depfile,
                     "Makefile-style depfile of the output (Ninja/Make/CMake DEPFILE)");
      sub.add_option("--cache", s->cache,
                     "content-addressed cache folder (input bytes, options, versions; entries "
                     "verified before use; may be shared over a network file system)");
      sub.add_option("--cache-max-bytes", s->cache_max_bytes,
                     "cap the cache at N bytes, evicting least recently used entries");
      sub.add_flag("--cache-key", s->print_cache_key,
                   "print each input's cache key and exit (bakes nothing)");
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
      const CLI::App* app = &sub;
      return [s, app](const Io& io) { return RunBake(*s, *app, io); };
    });

}  // namespace
}  // namespace st::cli
