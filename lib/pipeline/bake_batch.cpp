#include "pipeline/bake_batch.h"

#include <chrono>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/parallel.h"
#include "core/run_beside.h"
#include "core/run_child_processes.h"
#include "gltf/write_enriched_gltf.h"
#include "pipeline/analysis_report.h"
#include "pipeline/bake_analysis.h"
#include "pipeline/bake_cache.h"
#include "pipeline/plan_bake_jobs.h"
#include "stereotoon/version.h"

namespace st {
namespace fs = std::filesystem;
namespace {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void Say(const std::function<void(const std::string&)>& f, const std::string& s) {
  if (f) f(s);
}

std::string EscapeDep(const std::string& p) {
  std::string r;
  for (char c : p) {
    if (c == ' ' || c == '#' || c == '\\') r += '\\';
    if (c == '$') r += '$';
    r += c;
  }
  return r;
}

// Removes the wall-clock measurements from a report entry (timings_s, the objective search's
// time_search/time_check, the acceptance check's time_accept), leaving bytes that depend only
// on the inputs and options (build caches, Bazel).
void StripTimings(nlohmann::json* j) {
  if (j->is_object())
    for (const char* k : {"timings_s", "time_search", "time_check", "time_accept"}) j->erase(k);
  if (j->is_structured())
    for (auto it = j->begin(); it != j->end(); ++it) StripTimings(&it.value());
}

// Both or neither: the .drc first, then the .glb; a .drc whose .glb failed is removed.
Status WriteOutputs(const BakeJob& job, std::string_view glb, std::string_view drc) {
  if (!job.drc.empty())
    if (Status w = WriteFileAtomic(job.drc, drc); !w.ok()) return w;
  if (Status w = WriteFileAtomic(job.glb, glb); !w.ok()) {
    std::error_code ec;
    if (!job.drc.empty()) fs::remove(job.drc, ec);
    return w;
  }
  return Status::Ok();
}

Status WriteDepfile(const BakeBatchSettings& s, const BakeJob& job) {
  // Makefile syntax: every file this bake read, including the tool itself.
  std::string dep = EscapeDep(job.glb.string()) + ":";
  const auto add = [&dep](const std::string& file) {
    dep += ' ';
    dep += EscapeDep(file);
  };
  for (const fs::path& f : BakeInputFiles(job.input)) add(fs::absolute(f).string());
  if (!s.views.empty()) add(fs::absolute(s.views).string());
  if (!s.tool.empty()) add(s.tool.string());
  dep += '\n';
  return WriteFileAtomic(s.depfile, dep);
}

void LogAnalysis(const MeshAnalysis& a, const BakeJob& job, double encode_s, double total_s,
                 const BakeMessages& m) {
  if (!m.verbose) return;
  const StageTimings& t = a.timings;
  char line[512];
  std::snprintf(line, sizeof line,
                "timings_s: load %.3f, curvature %.3f, gbuffer %.3f, segments %.3f, light %.3f, "
                "offsets %.3f, depth %.3f, lines %.3f, encode %.3f, total %.3f",
                t.load, t.curvature, t.gbuffer, t.segments, t.light, t.offsets, t.depth, t.lines,
                encode_s, total_s);
  m.verbose(job.input.string() + ": " + line);
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const KeyframeAnalysis& ka = a.keyframes[k];
    std::snprintf(line, sizeof line,
                  "keyframe %zu: %zu segments, in range %.2f -> %.2f (light) -> %.2f (offsets, "
                  "%.2f of reachable); "
                  "depth MSE harmonic %.5f -> %.5f -> %.5f; %zu strokes, %zu contour segments",
                  k, ka.segments.count(), ka.final_light().in_range_initial, ka.final_light().in_range,
                  ka.offsets.ratio_offsets_default.empty() ? ka.final_light().in_range
                                                           : ka.offsets.in_range_offsets_default,
                  ka.offsets.ratio_offsets_default.empty() ? ka.final_light().in_range
                                                           : ka.offsets.in_range_offsets_reachable,
                  ka.depth_initial.mse_harmonic, ka.depth_light.mse_harmonic,
                  ka.depth_offsets.mse_harmonic, ka.strokes.strokes.size(),
                  ka.contours.contours.size());
    m.verbose(line);
  }
}

// Serves `job` from the cache when a verified entry exists. True on a hit.
bool ServeFromCache(const BakeBatchSettings& s, const BakeJob& job, const std::string& key,
                    const BakeMessages& m, nlohmann::json* report, Status* error) {
  CacheLookup hit = LookupCachedBake(s.cache, key, !job.drc.empty());
  if (!hit.warning.empty()) Say(m.warn, hit.warning);
  if (!hit.entry) return false;
  if (Status w = WriteOutputs(job, hit.entry->glb, hit.entry->drc.value_or("")); !w.ok()) {
    *error = w;
    return true;
  }
  *report = nlohmann::json::parse(hit.entry->report, nullptr, false);
  if (!report->is_object()) *report = nlohmann::json::object();
  (*report)["path"] = job.input.string();
  (*report)["output"] = job.glb.string();
  (*report)["cache"] = "hit";
  if (!s.timings) StripTimings(report);
  Say(m.info, job.input.string() + ": cache hit -> " + job.glb.string());
  return true;
}

void StoreInCache(const BakeBatchSettings& s, const std::string& key, const CachedBake& entry,
                  const BakeMessages& m) {
  if (Status w = StoreCachedBake(s.cache, key, entry); !w.ok()) {
    Say(m.warn, "not cached: " + w.message() + " (the bake itself is complete)");
    return;
  }
  if (s.cache_max_bytes > 0) {
    const CacheEviction ev = EvictCache(s.cache, s.cache_max_bytes);
    if (ev.removed > 0)
      Say(m.verbose, "cache: evicted " + std::to_string(ev.removed) + " least recently used " +
                         "entries (" + std::to_string(ev.bytes_before) + " -> " +
                         std::to_string(ev.bytes_after) + " bytes)");
  }
}

// The job's file bytes (drc empty when the job writes none). Mesh files: one Draco encode for
// both files (EncodeBakedFiles); glTF input: the input document enriched (lib/gltf) plus the
// baked asset's .drc.
Result<BakedFiles> EncodeOutputs(const MeshAnalysis& a, const BakeBatchSettings& s,
                                 const BakeJob& job) {
  const BakedAsset asset = BakedAssetFromAnalysis(a, s.analysis);
  const bool with_drc = !job.drc.empty();
  if (!a.gltf) return EncodeBakedFiles(asset, s.write, with_drc);
  EnrichedWriteOptions enriched;
  enriched.bake = s.write;
  Result<std::vector<std::uint8_t>> glb =
      EncodeEnrichedGlb(*a.gltf, a.gltf_ranges, a.loaded.weld.representative, asset, enriched);
  if (!glb.ok()) return glb.status();
  BakedFiles files;
  files.glb = std::move(*glb);
  if (with_drc) {
    Result<std::vector<std::uint8_t>> drc = EncodeDrc(asset, s.write);
    if (!drc.ok()) return drc.status();
    files.drc = std::move(*drc);
  }
  return files;
}

// Bakes one input; fills `report` (the input's entry). Returns an exit code.
// `label` non-empty: shown by the progress display ("[2/5] spot.obj").
int BakeOne(const BakeBatchSettings& s, const BakeJob& job, const BakeMessages& m,
            const std::string& label, nlohmann::json* report) {
  auto fail = [&](const Status& st) {
    if (m.error) m.error(st);
    return st.exit_code();
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::string key;
  if (!s.cache.empty()) {
    Result<std::string> k = BakeJobCacheKey(s, job);
    if (!k.ok()) return fail(k.status());
    key = *k;
    Status served;
    if (ServeFromCache(s, job, key, m, report, &served)) return served.ok() ? 0 : fail(served);
  }

  ProgressFn progress;
  if (!label.empty() && m.progress)
    progress = [&](const std::string& stage, int k) { m.progress(label, stage, k); };
  AnalysisOptions analysis = s.analysis;
  analysis.keep_images = false;  // nothing image-sized is baked (peak memory, issue 20)
  // Stage overlap (issue 20): with two threads or more, the last keyframe's report-only
  // matcher measures run on ThreadCount() - 1 threads beside the serial Draco encode.
  const int threads = ThreadCount();
  analysis.defer_report_metrics = threads > 1;
  Result<MeshAnalysis> a = AnalyzeMesh(job.input, s.views, analysis, -1, progress);
  if (progress && m.progress_done) m.progress_done();
  if (!a.ok()) return fail(a.status());
  for (const auto& r : a->loaded.repair.repairs) Say(m.info, job.input.string() + ": repaired: " + r);
  for (const auto& w : a->views.warnings) Say(m.warn, w);

  // Encode everything in memory first, so that a failure writes nothing.
  const auto te = std::chrono::steady_clock::now();
  std::future<void> metrics;
  if (HasPendingReportMetrics(*a))
    metrics = RunBeside(threads - 1, [&] { MeasurePendingReportMetrics(analysis, *a); });
  Result<BakedFiles> files = EncodeOutputs(*a, s, job);
  const double encode_s = Since(te);
  if (metrics.valid()) metrics.get();  // the analysis is complete from here on
  if (!files.ok()) return fail(files.status());
  const std::string glb_bytes(files->glb.begin(), files->glb.end()),
      drc_bytes(files->drc.begin(), files->drc.end());
  files = BakedFiles{};  // one copy of the bytes at a time
  if (Status w = WriteOutputs(job, glb_bytes, drc_bytes); !w.ok()) return fail(w);
  *report = InputReportJson(*a, s.analysis, job.input.string(), job.glb.string(), encode_s,
                            Since(t0));
  if (!s.timings) StripTimings(report);
  LogAnalysis(*a, job, encode_s, Since(t0), m);
  Say(m.info, "wrote " + job.glb.string() + " (" + std::to_string(glb_bytes.size()) + " bytes" +
                  (s.write.draco ? ", Draco" : ", uncompressed") + ")" +
                  (job.drc.empty() ? ""
                                   : " and " + job.drc.string() + " (" +
                                         std::to_string(drc_bytes.size()) + " bytes)"));
  if (!s.cache.empty()) {
    nlohmann::json cached = *report;
    StripTimings(&cached);  // an entry's bytes depend on its inputs only
    CachedBake entry{glb_bytes, std::nullopt, cached.dump()};
    if (!job.drc.empty()) entry.drc = drc_bytes;
    StoreInCache(s, key, entry, m);
    (*report)["cache"] = "miss";
  }
  if (!s.depfile.empty())
    if (Status w = WriteDepfile(s, job); !w.ok()) return fail(w);
  return 0;
}

nlohmann::json FailedEntry(const BakeJob& job, int code) {
  return {{"path", job.input.string()}, {"output", job.glb.string()}, {"error", code}};
}

}  // namespace

Result<BakeBatchResult> RunBakeBatch(const BakeBatchSettings& s, const BakeMessages& m) {
  Result<std::vector<BakeJob>> planned = PlanBakeJobs(s);
  if (!planned.ok()) return planned.status();
  BakeBatchResult r;
  r.jobs = std::move(*planned);
  const std::size_t n = r.jobs.size();
  if (!s.out_dir.empty()) {
    std::error_code ec;
    for (const BakeJob& j : r.jobs) fs::create_directories(j.glb.parent_path(), ec);
  }
  std::vector<nlohmann::json> entries(n);
  r.codes.assign(n, -1);
  if (s.jobs == 1 || n == 1) {
    for (std::size_t i = 0; i < n; ++i) {
      std::string label;
      if (n > 1) {  // "[i/n] "; appended piecewise (GCC 12 -Wrestrict misfires on "[" + str)
        label = '[';
        label += std::to_string(i + 1);
        label += '/';
        label += std::to_string(n);
        label += "] ";
      }
      label += r.jobs[i].input.filename().string();
      r.codes[i] = BakeOne(s, r.jobs[i], m, label, &entries[i]);
      if (r.codes[i] != 0) {
        entries[i] = FailedEntry(r.jobs[i], r.codes[i]);
        if (s.fail_fast) break;
      }
    }
  } else {
    // Each child bakes one input with threads / jobs worker threads and sends its report
    // entry back; messages carry the input path (stderr is shared).
    const int threads = std::max(1, ThreadCount() / s.jobs);
    const std::vector<ChildResult> done =
        RunInChildProcesses(n, s.jobs, s.fail_fast, [&](std::size_t i) {
          SetThreadCount(threads);
          nlohmann::json e;
          const int code = BakeOne(s, r.jobs[i], m, "", &e);
          return ChildJob{code, code == 0 ? e.dump() : std::string()};
        });
    for (std::size_t i = 0; i < n; ++i) {
      if (!done[i].started) {  // not started after --fail-fast, or fork failed
        if (done[i].code == 0) continue;
        r.codes[i] = done[i].code;
        if (m.error)
          m.error(ProcessingError(r.jobs[i].input.string() + ": cannot start a job process"));
        entries[i] = FailedEntry(r.jobs[i], r.codes[i]);
        continue;
      }
      r.codes[i] = done[i].code;
      if (done[i].signal != 0 && m.error)
        m.error(ProcessingError(r.jobs[i].input.string() + ": the job process died of signal " +
                                std::to_string(done[i].signal)));
      entries[i] = r.codes[i] == 0 ? nlohmann::json::parse(done[i].text, nullptr, false)
                                   : FailedEntry(r.jobs[i], r.codes[i]);
    }
  }

  int worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (r.codes[i] > 0) {
      ++r.failed;
      worst = std::max(worst, r.codes[i]);
    }
  r.report = {{"version", kVersion}, {"inputs", nlohmann::json::array()}};
  for (std::size_t i = 0; i < n; ++i)
    if (r.codes[i] != -1) r.report["inputs"].push_back(entries[i]);  // -1: never started
  if (!s.report.empty())
    if (Status w = WriteFileAtomic(s.report, r.report.dump(2) + "\n"); !w.ok()) return w;
  if (n > 1)
    Say(m.info, "bake: " + std::to_string(n - r.failed) + " of " + std::to_string(n) +
                    " inputs baked" + (r.failed ? ", " + std::to_string(r.failed) + " failed" : ""));
  r.exit_code = r.failed ? (n == 1 ? worst : static_cast<int>(Code::kProcessing)) : 0;
  return r;
}

}  // namespace st
