#include "core/large_blocks_on_huge_pages.h"

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/huge_pages.h"

// Sanitizer runtimes replace operator new themselves; there the policy is compiled out.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ST_LARGE_BLOCKS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ST_LARGE_BLOCKS 0
#endif
#endif
#if !defined(ST_LARGE_BLOCKS)
#if defined(__linux__)
#define ST_LARGE_BLOCKS 1
#else
#define ST_LARGE_BLOCKS 0
#endif
#endif

namespace st {

#if ST_LARGE_BLOCKS
namespace {

std::atomic<int> g_scopes{0};         // live LargeBlocksOnHugePages objects
std::atomic<int> g_vertex_scopes{0};  // those of them opened with kVertexArrayBytes

// A large block: 2 MiB aligned from malloc's posix_memalign (so std::free releases it, and
// malloc reuses it afterwards as any other block), its size rounded up to whole huge pages
// when the tail beyond the last one is at least half of one, advised before its first write.
// In a scratch scope (kVertexArrayBytes) every block is whole huge pages.
void* AllocateLarge(std::size_t n, bool whole) {
  const std::size_t tail = n % kHugePageBytes;
  const std::size_t len =
      tail != 0 && (whole || tail >= kHugePageBytes / 2) ? n - tail + kHugePageBytes : n;
  void* p = nullptr;
  if (::posix_memalign(&p, kHugePageBytes, len) != 0) return nullptr;
  AdviseHugePages(p, len);
  return p;
}

void* Allocate(std::size_t n) {
  if (n >= kVertexArrayBytes && g_scopes.load(std::memory_order_relaxed) > 0) {
    const bool scratch = g_vertex_scopes.load(std::memory_order_relaxed) > 0;
    if (n >= kLargeBlockBytes || scratch)
      if (void* p = AllocateLarge(n, scratch)) return p;
  }
  while (true) {
    if (void* p = std::malloc(n ? n : 1)) return p;
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}

}  // namespace

LargeBlocksOnHugePages::LargeBlocksOnHugePages(std::size_t smallest)
    : vertex_arrays_(smallest < kLargeBlockBytes) {
  if (vertex_arrays_) g_vertex_scopes.fetch_add(1, std::memory_order_relaxed);
  g_scopes.fetch_add(1, std::memory_order_relaxed);
}
LargeBlocksOnHugePages::~LargeBlocksOnHugePages() {
  g_scopes.fetch_sub(1, std::memory_order_relaxed);
  if (vertex_arrays_) g_vertex_scopes.fetch_sub(1, std::memory_order_relaxed);
}
bool LargeBlocksOnHugePages::Available() {
  return true;
}

#else

LargeBlocksOnHugePages::LargeBlocksOnHugePages(std::size_t smallest)
    : vertex_arrays_(smallest < kLargeBlockBytes) {}
LargeBlocksOnHugePages::~LargeBlocksOnHugePages() = default;
bool LargeBlocksOnHugePages::Available() {
  return false;
}

#endif

}  // namespace st

#if ST_LARGE_BLOCKS
// The replaceable allocation function ([new.delete.single]); libstdc++'s array and nothrow
// forms call it, and its operator delete (std::free) releases what it returns.
void* operator new(std::size_t n) {
  return st::Allocate(n);
}
#endif
