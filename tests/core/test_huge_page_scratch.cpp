// core/huge_page_scratch.h: the regions are where the header says (in order, 64-byte aligned,
// inside 2 MiB-aligned blocks of whole huge pages, no two overlapping, blocks below the heap
// policy's mmap threshold), they hold what is written to them, and the object frees cleanly
// with and without kept advice. Nothing here depends on whether the kernel grants huge pages.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "core/huge_page_scratch.h"
#include "core/huge_pages.h"
#include "core/reuse_large_heap_blocks.h"

namespace st {
namespace {

using Span = std::pair<std::uintptr_t, std::uintptr_t>;

// Checks the layout of `s` for the region sizes `bytes` and returns the regions' spans.
std::vector<Span> CheckLayout(const HugePageScratch& s, const std::vector<std::size_t>& bytes) {
  std::vector<Span> spans;
  for (const auto& b : s.blocks()) {
    const auto p = reinterpret_cast<std::uintptr_t>(b.p);
    EXPECT_EQ(p % kHugePageBytes, 0u);
    EXPECT_EQ(b.bytes % kHugePageBytes, 0u);
    EXPECT_GT(b.bytes, 0u);
    EXPECT_LT(b.bytes + kHugePageBytes, kHeapLargeBlockBytes);
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const auto a = reinterpret_cast<std::uintptr_t>(s.region(i));
    EXPECT_EQ(a % 64, 0u) << i;
    bool inside = false;
    for (const auto& b : s.blocks()) {
      const auto p = reinterpret_cast<std::uintptr_t>(b.p);
      inside = inside || (a >= p && a + bytes[i] <= p + b.bytes);
    }
    EXPECT_TRUE(inside) << i;
    spans.push_back({a, a + bytes[i]});
  }
  for (std::size_t i = 0; i < spans.size(); ++i)
    for (std::size_t j = i + 1; j < spans.size(); ++j)
      EXPECT_TRUE(spans[i].second <= spans[j].first || spans[j].second <= spans[i].first)
          << i << " overlaps " << j;
  return spans;
}

TEST(HugePageScratch, RegionsAreAlignedDisjointAndInsideWholeHugePageBlocks) {
  const std::vector<std::size_t> bytes = {1, 0, 3 * kHugePageBytes + 5, 100, 64, 4097};
  HugePageScratch s({bytes[0], bytes[1], bytes[2], bytes[3], bytes[4], bytes[5]});
  CheckLayout(s, bytes);
  ASSERT_EQ(s.blocks().size(), 1u);  // all of it fits one block
  // Packed in order: each region starts after the previous one.
  for (std::size_t i = 1; i < bytes.size(); ++i)
    EXPECT_GE(reinterpret_cast<std::uintptr_t>(s.region(i)),
              reinterpret_cast<std::uintptr_t>(s.region(i - 1)) + bytes[i - 1]);
  // At most one huge page beyond the request.
  std::size_t total = 0;
  for (std::size_t n : bytes) total += (n + 63) / 64 * 64;
  EXPECT_LT(s.blocks()[0].bytes, total + kHugePageBytes);
}

TEST(HugePageScratch, RegionsBeyondOneBlockStartAnotherBelowTheMmapThreshold) {
  // 3 × 24 MiB: two fit a block below the threshold, the third starts a second one.
  const std::size_t r = std::size_t{24} << 20;
  const std::vector<std::size_t> bytes = {r, r, r};
  HugePageScratch s({r, r, r}, 2 * kHugePageBytes);
  CheckLayout(s, bytes);
  EXPECT_EQ(s.blocks().size(), 2u);
}

TEST(HugePageScratch, RegionsKeepTheirBytes) {
  const std::vector<std::size_t> bytes = {kHugePageBytes + 17, 3, 5 * 4096 + 1};
  for (std::size_t keep : {~std::size_t{0}, std::size_t{0}}) {
    HugePageScratch s({bytes[0], bytes[1], bytes[2]}, keep);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      auto* p = s.region_as<unsigned char>(i);
      for (std::size_t k = 0; k < bytes[i]; ++k) p[k] = static_cast<unsigned char>(k * 7 + i);
    }
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const auto* p = s.region_as<unsigned char>(i);
      for (std::size_t k = 0; k < bytes[i]; ++k)
        ASSERT_EQ(p[k], static_cast<unsigned char>(k * 7 + i)) << i << " " << k;
    }
  }  // destructors: advice withdrawn (and kept inside regions for keep = 0), blocks freed
}

}  // namespace
}  // namespace st
