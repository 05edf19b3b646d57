#include "core/check_outputs.h"

#include <sys/stat.h>

#include <map>

namespace st {
namespace fs = std::filesystem;

namespace {

// Equal for the same file: device and inode when it exists, else the resolved path.
std::string Identity(const fs::path& p) {
  struct stat st {};
  // append(): GCC 12 at -O3 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string id;
  if (::stat(p.c_str(), &st) == 0)
    return id.append("i").append(std::to_string(st.st_dev)).append(":").append(
        std::to_string(st.st_ino));
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  fs::path r = fs::weakly_canonical(abs, ec);
  return id.append("p").append((ec ? abs.lexically_normal() : r).string());
}

std::string Describe(const NamedFile& f) { return f.role + " " + f.path.string(); }

}  // namespace

bool SameFile(const fs::path& a, const fs::path& b) { return Identity(a) == Identity(b); }

Status CheckOutputsAgainstInputs(const std::vector<NamedFile>& inputs,
                                 const std::vector<NamedFile>& outputs) {
  std::map<std::string, const NamedFile*> in_ids;
  for (const NamedFile& in : inputs)
    if (!in.path.empty()) in_ids.emplace(Identity(in.path), &in);
  std::map<std::string, const NamedFile*> out_ids;
  for (const NamedFile& o : outputs) {
    if (o.path.empty()) continue;
    const std::string id = Identity(o.path);
    if (auto it = in_ids.find(id); it != in_ids.end())
      return {Code::kUsage, Describe(o) + " is the same file as the " + Describe(*it->second) +
                                ": writing it would destroy the input; choose another output name"};
    if (auto [it, fresh] = out_ids.emplace(id, &o); !fresh)
      return {Code::kUsage, Describe(o) + " and " + Describe(*it->second) +
                                " are the same file: give each output its own name"};
  }
  return Status::Ok();
}

}  // namespace st
