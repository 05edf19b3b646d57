#pragma once
// SHA-256 of bytes, as lowercase hex (OpenSSL's libcrypto; docs/dependencies.md). Used where a
// file's content must be named or checked: the bake cache's keys and the integrity check of
// its entries (lib/pipeline/bake_cache.h). Not a secret: a cache is a build artefact, the hash
// only has to make accidental collisions and undetected corruption impossible in practice.

#include <memory>
#include <string>
#include <string_view>

namespace st {

class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;

  // Appends `bytes`. AddField also appends the length first, so that a sequence of fields
  // ("ab","c") never hashes like ("a","bc").
  void Add(std::string_view bytes);
  void AddField(std::string_view bytes);
  // The 64 hex digits of the digest of everything added; the hasher is spent afterwards.
  std::string Hex();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// SHA-256 of `bytes` as 64 hex digits.
std::string Sha256Hex(std::string_view bytes);

}  // namespace st
