#include "pipeline/plan_bake_jobs.h"

#include <algorithm>
#include <map>

#include "core/atomic_file.h"
#include "core/check_outputs.h"
#include "gltf/read_gltf.h"
#include "mesh/read_mesh.h"
#include "pipeline/bake_cache.h"

namespace st {
namespace fs = std::filesystem;
namespace {

// The meshes of the inputs: files as given, folders expanded to the files inside whose
// extension a mesh or glTF reader knows (mesh/read_mesh.h, gltf/read_gltf.h), in name order.
Result<std::vector<fs::path>> ExpandInputs(const std::vector<fs::path>& inputs) {
  std::vector<fs::path> out;
  for (const fs::path& in : inputs) {
    std::error_code ec;
    if (!fs::is_directory(in, ec)) {
      out.push_back(in);
      continue;
    }
    std::vector<fs::path> found;
    for (fs::directory_iterator it(in, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec) &&
          (MeshFormatFromPath(it->path()) != MeshFormat::kUnknown || IsGltfPath(it->path())))
        found.push_back(it->path());
    if (ec) return InvalidInput(in.string() + ": cannot list the folder (" + ec.message() + ")");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  if (out.empty()) return InvalidInput("no mesh files found in the given folder(s)");
  return out;
}

fs::path Absolute(const fs::path& p) {
  std::error_code ec;
  return fs::absolute(p, ec).lexically_normal();
}

// The deepest folder containing every input (absolute).
fs::path CommonFolder(const std::vector<fs::path>& files) {
  fs::path common = Absolute(files.front()).parent_path();
  for (const fs::path& f : files) {
    const fs::path dir = Absolute(f).parent_path();
    fs::path shared;
    auto a = common.begin(), b = dir.begin();
    for (; a != common.end() && b != dir.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

// Refused before any work: every output name claimed by several inputs.
Status CheckCollisions(const std::vector<BakeJob>& jobs, bool keep_tree) {
  std::map<std::string, std::vector<std::size_t>> by_output;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    by_output[Absolute(jobs[i].glb).string()].push_back(i);
  std::string list;
  int collisions = 0;
  for (const auto& [out, users] : by_output) {
    if (users.size() < 2) continue;
    ++collisions;
    // append(): GCC 12 at -O3 warns falsely (-Wrestrict) on "literal" + std::string.
    list.append("\n  ").append(jobs[users.front()].glb.string()).append(" <-");
    for (std::size_t i : users) list.append(" ").append(jobs[i].input.string());
  }
  if (collisions == 0) return Status::Ok();
  return {Code::kUsage,
          std::to_string(collisions) + " output name" + (collisions > 1 ? "s are" : " is") +
              " claimed by several inputs (each bake would overwrite the other):" + list +
              "\n" +
              (keep_tree ? "rename the inputs or bake them into different --out-dir folders"
                         : "pass --keep-tree to mirror the input folders under --out-dir, or "
                           "rename the inputs")};
}

}  // namespace

std::vector<fs::path> BakeInputFiles(const fs::path& input) {
  std::vector<fs::path> files = {input};
  if (IsGltfPath(input)) {
    // A .gltf's buffers and images are part of the input (an unreadable document is reported
    // by the bake itself).
    Result<std::vector<fs::path>> refs = GltfReferencedFiles(input);
    if (refs.ok()) files.insert(files.end(), refs->begin(), refs->end());
  }
  return files;
}

Result<std::vector<BakeJob>> PlanBakeJobs(const BakeBatchSettings& s) {
  if (s.inputs.empty()) return Status{Code::kUsage, "no input mesh given"};
  if (s.jobs < 1) return Status{Code::kUsage, "-j must be >= 1"};
  Result<std::vector<fs::path>> files = ExpandInputs(s.inputs);
  if (!files.ok()) return files.status();
  std::vector<BakeJob> jobs;
  if (files->size() == 1 && s.out_dir.empty()) {
    if (s.output.empty())
      return Status{Code::kUsage, "-o OUT.glb (or --out-dir DIR) is required"};
    jobs.push_back({files->front(), s.output, s.drc});
  } else {
    if (s.out_dir.empty())
      return Status{Code::kUsage, "several inputs need --out-dir DIR (outputs DIR/<stem>.glb)"};
    if (!s.output.empty() || !s.drc.empty())
      return Status{Code::kUsage, "-o/--drc name one output: with --out-dir use --write-drc"};
    if (!s.depfile.empty() && files->size() > 1)
      return Status{Code::kUsage, "--depfile describes one output: bake one input per command"};
    const fs::path common = s.keep_tree ? CommonFolder(*files) : fs::path();
    for (const fs::path& in : *files) {
      const fs::path rel = s.keep_tree
                               ? Absolute(in).lexically_relative(common).parent_path()
                               : fs::path();
      const fs::path base = s.out_dir / rel / in.stem();
      BakeJob j{in, base.string() + ".glb", ""};
      if (s.write_drc) j.drc = base.string() + ".drc";
      jobs.push_back(j);
    }
    if (Status c = CheckCollisions(jobs, s.keep_tree); !c.ok()) return c;
  }
  if (s.keep_tree && s.out_dir.empty())
    return Status{Code::kUsage, "--keep-tree names outputs under --out-dir: give --out-dir DIR"};

  // No output may be an input, or another output.
  std::vector<NamedFile> ins, outs;
  for (const BakeJob& j : jobs)
    for (const fs::path& f : BakeInputFiles(j.input))
      ins.push_back({f == j.input ? "input" : "file read by " + j.input.string() + ":", f});
  if (!s.views.empty()) ins.push_back({"--views", s.views});
  for (const BakeJob& j : jobs) {
    outs.push_back({s.out_dir.empty() ? "-o" : "output", j.glb});
    outs.push_back({s.out_dir.empty() ? "--drc" : "output", j.drc});
  }
  outs.push_back({"--report", s.report});
  outs.push_back({"--depfile", s.depfile});
  if (Status c = CheckOutputsAgainstInputs(ins, outs); !c.ok()) return c;
  return jobs;
}

Result<std::string> BakeJobCacheKey(const BakeBatchSettings& s, const BakeJob& job) {
  CacheKeyInputs k;
  for (const fs::path& f : BakeInputFiles(job.input)) {
    std::error_code ec;
    if (fs::exists(f, ec) && !fs::is_regular_file(f, ec))
      return Status{Code::kUsage, f.string() +
                                      ": --cache reads an input twice (key, then bake), which a "
                                      "pipe or FIFO cannot give: bake it without --cache"};
    Result<std::string> b = ReadFileBytes(f);
    if (!b.ok()) return b.status();
    k.file_bytes.push_back(std::move(*b));
  }
  if (!s.views.empty()) {
    Result<std::string> b = ReadFileBytes(s.views);
    if (!b.ok()) return b.status();
    k.file_bytes.push_back(std::move(*b));
  } else {
    k.file_bytes.push_back("(default views)");
  }
  k.settings = s.settings_key;
  return BakeCacheKey(k);
}

}  // namespace st
