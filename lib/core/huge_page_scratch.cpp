#include "core/huge_page_scratch.h"

#include <cstdlib>
#include <new>

#include "core/huge_pages.h"
#include "core/reuse_large_heap_blocks.h"

namespace st {
namespace {

constexpr std::size_t kAlign = 64;
// The largest block: posix_memalign asks malloc for the size plus the alignment, and all of it
// must stay below the heap policy's mmap threshold to come from (and go back to) the heap.
constexpr std::size_t kMaxBlockBytes = kHeapLargeBlockBytes - 2 * kHugePageBytes;

std::size_t RoundUp(std::size_t n, std::size_t to) {
  return (n + to - 1) / to * to;
}

}  // namespace

HugePageScratch::HugePageScratch(std::initializer_list<std::size_t> bytes, std::size_t keep_inside)
    : bytes_(bytes), keep_inside_(keep_inside) {
  // Pack in order: a region starts a new block when it does not fit in the current one.
  std::vector<std::size_t> block_of, offset;
  std::vector<std::size_t> block_bytes;
  for (std::size_t n : bytes) {
    const std::size_t len = RoundUp(n, kAlign);
    if (block_bytes.empty() || block_bytes.back() + len > kMaxBlockBytes) block_bytes.push_back(0);
    block_of.push_back(block_bytes.size() - 1);
    offset.push_back(block_bytes.back());
    block_bytes.back() += len;
  }
  blocks_.reserve(block_bytes.size());
  for (std::size_t n : block_bytes) {
    const std::size_t len = RoundUp(n > 0 ? n : 1, kHugePageBytes);
    void* p = nullptr;
    if (::posix_memalign(&p, kHugePageBytes, len) != 0) {
      for (const Block& b : blocks_) std::free(b.p);
      throw std::bad_alloc();
    }
    AdviseHugePages(p, len);
    blocks_.push_back({p, len});
  }
  regions_.reserve(block_of.size());
  for (std::size_t i = 0; i < block_of.size(); ++i)
    regions_.push_back(static_cast<char*>(blocks_[block_of[i]].p) + offset[i]);
}

HugePageScratch::~HugePageScratch() {
  for (const Block& b : blocks_) WithdrawHugePages(b.p, b.bytes);  // whole huge pages
  for (std::size_t i = 0; i < regions_.size(); ++i)
    if (bytes_[i] >= keep_inside_) AdviseHugePages(regions_[i], bytes_[i]);
  for (const Block& b : blocks_) std::free(b.p);
}

}  // namespace st
