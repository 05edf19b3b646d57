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

std::atomic<int> g_scopes{0};             // live LargeBlocksOnHugePages objects
std::atomic<int> g_vertex_scopes{0};      // those of them opened with kVertexArrayBytes
std::atomic<int> g_small_tail_scopes{0};  // those opened with HugePageTails::kSmallPages

// A large block: 2 MiB aligned from malloc's posix_memalign (so std::free releases it, and
// malloc reuses it afterwards as any other block), its size rounded up to whole huge pages
// when the tail beyond the last one is at least half of one, advised before its first write.
// In a scratch scope (kVertexArrayBytes) every block is whole huge pages; while a
// HugePageTails::kSmallPages scope is open (and no scratch scope), no tail is rounded.
void* AllocateLarge(std::size_t n, bool whole, bool small_tails) {
  const std::size_t tail = n % kHugePageBytes;
  const bool round = whole || (!small_tails && tail >= kHugePageBytes / 2);
  const std::size_t len = tail != 0 && round ? n - tail + kHugePageBytes : n;
  void* p = nullptr;
  if (::posix_memalign(&p, kHugePageBytes, len) != 0) return nullptr;
  AdviseHugePages(p, len);
  return p;
}

void* Allocate(std::size_t n) {
  if (n >= kVertexArrayBytes && g_scopes.load(std::memory_order_relaxed) > 0) {
    const bool scratch = g_vertex_scopes.load(std::memory_order_relaxed) > 0;
    const bool small_tails = g_small_tail_scopes.load(std::memory_order_relaxed) > 0;
    // Below one huge page, a block whose tail stays in 4 KiB pages gains nothing.
    if ((n >= kLargeBlockBytes || scratch) && (scratch || !small_tails || n >= kHugePageBytes))
      if (void* p = AllocateLarge(n, scratch, small_tails)) return p;
  }
  while (true) {
    if (void* p = std::malloc(n ? n : 1)) return p;
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}

}  // namespace

LargeBlocksOnHugePages::LargeBlocksOnHugePages(std::size_t smallest, HugePageTails tails)
    : vertex_arrays_(smallest < kLargeBlockBytes),
      small_tails_(tails == HugePageTails::kSmallPages) {
  if (vertex_arrays_) g_vertex_scopes.fetch_add(1, std::memory_order_relaxed);
  if (small_tails_) g_small_tail_scopes.fetch_add(1, std::memory_order_relaxed);
  g_scopes.fetch_add(1, std::memory_order_relaxed);
}
LargeBlocksOnHugePages::~LargeBlocksOnHugePages() {
  g_scopes.fetch_sub(1, std::memory_order_relaxed);
  if (small_tails_) g_small_tail_scopes.fetch_sub(1, std::memory_order_relaxed);
  if (vertex_arrays_) g_vertex_scopes.fetch_sub(1, std::memory_order_relaxed);
}
bool LargeBlocksOnHugePages::Available() {
  return true;
}

#else

LargeBlocksOnHugePages::LargeBlocksOnHugePages(std::size_t smallest, HugePageTails tails)
    : vertex_arrays_(smallest < kLargeBlockBytes),
      small_tails_(tails == HugePageTails::kSmallPages) {}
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
