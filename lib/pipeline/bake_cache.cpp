#include "pipeline/bake_cache.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <tuple>

#include "bake/baked_asset.h"
#include "core/atomic_file.h"
#include "core/content_hash.h"
#include "stereotoon/version.h"

namespace st {
namespace fs = std::filesystem;
namespace {

constexpr const char* kMagic = "stereotoon-cache-entry 1\n";
constexpr const char* kEntryExtension = ".bake";

struct Part {
  std::string name;
  const std::string* bytes;
};

std::vector<Part> PartsOf(const CachedBake& e) {
  std::vector<Part> parts = {{"glb", &e.glb}};
  if (e.drc) parts.push_back({"drc", &*e.drc});
  parts.push_back({"report", &e.report});
  return parts;
}

}  // namespace

std::string BakeCacheKey(const CacheKeyInputs& in) {
  ContentHasher h;
  h.AddField("stereotoon bake cache");
  h.AddField(kVersion);
  h.AddField(std::to_string(kBakedFormatVersion));
  h.AddField(std::to_string(in.file_bytes.size()));
  for (const std::string& b : in.file_bytes) h.AddField(b);
  h.AddField(in.settings);
  return h.Hex();
}

fs::path CacheEntryPath(const fs::path& dir, const std::string& key) {
  return dir / key.substr(0, 2) / (key + kEntryExtension);
}

std::string EncodeCacheEntry(const std::string& key, const CachedBake& entry) {
  nlohmann::json header = {{"key", key}, {"parts", nlohmann::json::array()}};
  for (const Part& p : PartsOf(entry))
    header["parts"].push_back(
        {{"name", p.name}, {"size", p.bytes->size()}, {"sha256", Sha256Hex(*p.bytes)}});
  std::string out = kMagic + header.dump() + "\n";
  for (const Part& p : PartsOf(entry)) out += *p.bytes;
  return out;
}

Result<CachedBake> DecodeCacheEntry(const std::string& key, const std::string& bytes) {
  const std::string magic = kMagic;
  if (bytes.compare(0, magic.size(), magic) != 0) return InvalidInput("not a cache entry");
  const std::size_t eol = bytes.find('\n', magic.size());
  if (eol == std::string::npos) return InvalidInput("truncated in its header");
  const nlohmann::json header =
      nlohmann::json::parse(bytes.begin() + magic.size(), bytes.begin() + eol, nullptr, false);
  if (header.is_discarded() || !header.is_object() || !header.contains("parts") ||
      !header["parts"].is_array())
    return InvalidInput("unreadable header");
  if (header.value("key", std::string()) != key) return InvalidInput("stored under another key");
  CachedBake e;
  std::size_t at = eol + 1;
  bool has_glb = false, has_report = false;
  for (const auto& p : header["parts"]) {
    if (!p.is_object() || !p.contains("size") || !p["size"].is_number_unsigned())
      return InvalidInput("unreadable header");
    const std::uint64_t size = p["size"].get<std::uint64_t>();
    if (size > bytes.size() - at)
      return InvalidInput("truncated: " + std::to_string(bytes.size()) + " bytes");
    std::string part = bytes.substr(at, size);
    at += size;
    if (Sha256Hex(part) != p.value("sha256", std::string()))
      return InvalidInput("part '" + p.value("name", std::string()) + "' fails its SHA-256 check");
    const std::string name = p.value("name", std::string());
    if (name == "glb") {
      e.glb = std::move(part);
      has_glb = true;
    } else if (name == "drc") {
      e.drc = std::move(part);
    } else if (name == "report") {
      e.report = std::move(part);
      has_report = true;
    }
  }
  if (at != bytes.size())
    return InvalidInput(std::to_string(bytes.size() - at) + " unexpected bytes after the parts");
  if (!has_glb || !has_report) return InvalidInput("incomplete: no .glb or report part");
  return e;
}

CacheLookup LookupCachedBake(const fs::path& dir, const std::string& key, bool need_drc) {
  CacheLookup r;
  const fs::path path = CacheEntryPath(dir, key);
  std::error_code ec;
  if (!fs::exists(path, ec)) return r;
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return r;  // vanished (evicted) or unreadable: a miss
  Result<CachedBake> e = DecodeCacheEntry(key, *bytes);
  if (!e.ok()) {
    fs::remove(path, ec);
    r.warning = "cache entry " + path.string() + " is bad (" + e.status().message() +
                "): removed; baking again";
    return r;
  }
  if (need_drc && !e->drc) return r;  // stored without .drc: bake again and store with it
  ::utimensat(AT_FDCWD, path.c_str(), nullptr, 0);  // "recently used" for eviction
  r.entry = std::move(*e);
  return r;
}

Status StoreCachedBake(const fs::path& dir, const std::string& key, const CachedBake& entry) {
  const fs::path path = CacheEntryPath(dir, key);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec)
    return OutputError("cannot create the cache folder " + path.parent_path().string() + " (" +
                       ec.message() + ")");
  return WriteFileAtomic(path, EncodeCacheEntry(key, entry));
}

CacheEviction EvictCache(const fs::path& dir, std::uint64_t max_bytes) {
  CacheEviction ev;
  struct Entry {
    std::int64_t sec, nsec;
    std::string path;
    std::uint64_t size;
  };
  std::vector<Entry> entries;
  std::error_code ec;
  for (fs::directory_iterator sub(dir, ec), end; !ec && sub != end; sub.increment(ec)) {
    if (!sub->is_directory(ec)) continue;
    std::error_code ec2;
    for (fs::directory_iterator it(sub->path(), ec2), e2; !ec2 && it != e2; it.increment(ec2)) {
      if (it->path().extension() != kEntryExtension) continue;
      struct stat st {};
      if (::stat(it->path().c_str(), &st) != 0) continue;
      entries.push_back({st.st_mtim.tv_sec, st.st_mtim.tv_nsec, it->path().string(),
                         static_cast<std::uint64_t>(st.st_size)});
      ev.bytes_before += static_cast<std::uint64_t>(st.st_size);
    }
  }
  ev.bytes_after = ev.bytes_before;
  if (max_bytes == 0 || ev.bytes_before <= max_bytes) return ev;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.sec, a.nsec, a.path) < std::tie(b.sec, b.nsec, b.path);
  });
  for (const Entry& e : entries) {
    if (ev.bytes_after <= max_bytes) break;
    std::error_code rec;
    fs::remove(e.path, rec);  // another process may have removed it already
    ev.bytes_after -= e.size;
    ++ev.removed;
  }
  return ev;
}

}  // namespace st
