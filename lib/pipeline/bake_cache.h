#pragma once
// The bake cache (`bake --cache DIR`; docs/pipeline.md "Cache", docs/robustness.md "Cache").
//
// Key: SHA-256 over the bytes of every input file of a bake (the mesh, the views file, and
// files the mesh refers to), the serialized settings (every option that can change the
// output: the CLI serializes all of its options except a short list that cannot, so an
// option added later is in the key by default) and the tool and format versions. The input
// paths are not in the key: the cache is content-addressed.
//
// Entry: one file DIR/<key[0..1]>/<key>.bake holding a header line, a JSON line listing the
// parts (name, size, SHA-256) and the parts' bytes: the .glb, optionally the .drc, and the
// report entry. An entry is written whole with WriteFileAtomic (temporary file + rename) and
// verified whole before it is served: its size, the key it names and every part's hash. A bad
// entry (truncated, corrupt, from another key) is reported, removed and recomputed.
//
// Shared by several processes or machines (NFS, SMB, any network file system whose rename
// within a folder is atomic): writers never lock; two writers of one key write the same
// bytes (bakes are deterministic) and the last rename wins; a reader reads one complete
// entry or none. Assumptions: rename(2) within a folder is atomic and a successful fsync+close
// makes the bytes visible to other clients (close-to-open consistency, as NFS gives); clocks
// need not agree (eviction order uses the file times the server sets).
//
// Size cap (`--cache-max-bytes N`): after storing, entries are evicted least recently used
// first (a hit refreshes the entry's modification time) until the cache holds at most N bytes.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace st {

struct CacheKeyInputs {
  std::vector<std::string> file_bytes;  // the contents of every input file, in a fixed order
  std::string settings;                 // the serialized output-changing settings
};

// 64 hex digits. Includes the tool version and the baked format version.
std::string BakeCacheKey(const CacheKeyInputs& inputs);

struct CachedBake {
  std::string glb;
  std::optional<std::string> drc;  // absent when the bake that stored it wrote no .drc
  std::string report;              // the report entry (JSON text) without timings
};

struct CacheLookup {
  std::optional<CachedBake> entry;  // a verified entry, or none
  std::string warning;              // non-empty when a bad entry was found and removed
};

std::filesystem::path CacheEntryPath(const std::filesystem::path& dir, const std::string& key);

// A verified entry for `key` (one with a .drc when `need_drc`), refreshing its time for the
// LRU order; a missing or unreadable entry is a miss, a bad one a miss with a warning.
CacheLookup LookupCachedBake(const std::filesystem::path& dir, const std::string& key,
                             bool need_drc);

// Stores an entry atomically. Errors (Code::kOutput) mean "not cached": the caller warns and
// goes on.
Status StoreCachedBake(const std::filesystem::path& dir, const std::string& key,
                       const CachedBake& entry);

// Entries serialized and parsed (exposed for tests).
std::string EncodeCacheEntry(const std::string& key, const CachedBake& entry);
Result<CachedBake> DecodeCacheEntry(const std::string& key, const std::string& bytes);

struct CacheEviction {
  std::uint64_t bytes_before = 0, bytes_after = 0;
  int removed = 0;
};

// Removes least recently used entries until the cache holds at most `max_bytes` (0: no cap).
CacheEviction EvictCache(const std::filesystem::path& dir, std::uint64_t max_bytes);

}  // namespace st
