#include "core/content_hash.h"

#include <openssl/evp.h>

#include <cassert>
#include <cstdint>

namespace st {

struct ContentHasher::State {
  EVP_MD_CTX* ctx = nullptr;
};

ContentHasher::ContentHasher() : state_(std::make_unique<State>()) {
  state_->ctx = EVP_MD_CTX_new();
  [[maybe_unused]] const int ok = EVP_DigestInit_ex(state_->ctx, EVP_sha256(), nullptr);
  assert(state_->ctx && ok == 1);
}

ContentHasher::~ContentHasher() { EVP_MD_CTX_free(state_->ctx); }

void ContentHasher::Add(std::string_view bytes) {
  EVP_DigestUpdate(state_->ctx, bytes.data(), bytes.size());
}

void ContentHasher::AddField(std::string_view bytes) {
  unsigned char n[8];
  const std::uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) n[i] = static_cast<unsigned char>(size >> (8 * i));
  EVP_DigestUpdate(state_->ctx, n, sizeof n);
  Add(bytes);
}

std::string ContentHasher::Hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(state_->ctx, digest, &len);
  static const char* kHex = "0123456789abcdef";
  std::string s;
  s.reserve(2 * len);
  for (unsigned int i = 0; i < len; ++i) {
    s += kHex[digest[i] >> 4];
    s += kHex[digest[i] & 15];
  }
  return s;
}

std::string Sha256Hex(std::string_view bytes) {
  ContentHasher h;
  h.Add(bytes);
  return h.Hex();
}

}  // namespace st
