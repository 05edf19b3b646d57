#pragma once
// Transparent huge pages for large buffers that are written once from start to end (a file's
// bytes, a reader's scratch): advice to the kernel to back the whole 2 MiB pages inside a
// buffer with huge pages, so that first touching it takes one page fault per 2 MiB instead of
// one per 4 KiB. On the 2-core VM of docs/benchmarks.md a first-touched 4 KiB page costs
// ~2.7 us (zeroing included): 4500 of them for an 18 MB binary STL's bytes, more than the
// parse (issue 20). Only advice: where the kernel declines (transparent_hugepage "never", no
// free huge page) nothing changes; pages outside the buffer are never named, so the resident
// size stays the buffer's own. Call it before the buffer's pages are first written.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <utility>

namespace st {

inline constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{1} << 21;

// [begin, end) of the whole huge pages inside [p, p + n); begin >= end when there is none.
inline std::pair<std::uintptr_t, std::uintptr_t> HugePageRange(const void* p, std::size_t n) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return {(a + kHugePageBytes - 1) & ~(kHugePageBytes - 1), (a + n) & ~(kHugePageBytes - 1)};
}

inline void AdviseHugePages(void* p, std::size_t n) {
  const auto [b, e] = HugePageRange(p, n);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
}

// The advice taken back over the same whole huge pages (core/huge_page_scratch.h: memory that
// returns to the heap as 4 KiB pages).
inline void WithdrawHugePages(void* p, std::size_t n) {
  const auto [b, e] = HugePageRange(p, n);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_NOHUGEPAGE);
}

}  // namespace st
