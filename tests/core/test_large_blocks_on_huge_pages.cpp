// Large blocks on transparent huge pages while a scope is open
// (lib/core/large_blocks_on_huge_pages.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/huge_pages.h"
#include "core/large_blocks_on_huge_pages.h"

namespace st {
namespace {

// The VmFlags of the mapping that holds p (/proc/self/smaps), "" when not found.
std::string VmFlagsAt(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    unsigned long long lo = 0, hi = 0;
    char dash = 0;
    if (std::sscanf(line.c_str(), "%llx%c%llx", &lo, &dash, &hi) == 3 && dash == '-') {
      inside = lo <= a && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

bool Aligned(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % kHugePageBytes == 0;
}

TEST(LargeBlocksOnHugePages, LargeVectorsInAScopeStartOnAnAdvisedHugePage) {
  if (!LargeBlocksOnHugePages::Available()) GTEST_SKIP() << "sanitizer build or not Linux";
  std::vector<std::uint32_t> big, nested;
  {
    const LargeBlocksOnHugePages scope;
    big.resize((5 << 20) / 4);  // 5 MiB: two whole huge pages and a 1 MiB tail
    {
      const LargeBlocksOnHugePages inner;  // scopes nest
      nested.resize((1 << 20) / 4);        // 1 MiB: the smallest large block
    }
    std::vector<char> small(100000);  // below kLargeBlockBytes: plain malloc, never advised
    EXPECT_EQ(VmFlagsAt(small.data()).find(" hg"), std::string::npos);
  }
  ASSERT_TRUE(Aligned(big.data()));
  ASSERT_TRUE(Aligned(nested.data()));
  // MADV_HUGEPAGE shows as "hg" in the mapping's flags (whatever the kernel then backs it with).
  EXPECT_NE(VmFlagsAt(big.data()).find(" hg"), std::string::npos) << VmFlagsAt(big.data());
  EXPECT_NE(VmFlagsAt(big.data() + big.size() - 1).find(" hg"), std::string::npos);
  EXPECT_NE(VmFlagsAt(nested.data()).find(" hg"), std::string::npos);
  for (std::size_t i = 0; i < big.size(); i += 4096) big[i] = static_cast<std::uint32_t>(i);
  EXPECT_EQ(big[4096 * 3], 4096u * 3);
  // Freed with delete (std::free) like any block, and the memory is malloc's again.
  big = {};
  nested = {};
  std::vector<std::uint32_t> after((5 << 20) / 4, 7u);
  EXPECT_EQ(after.back(), 7u);
}

// A scratch scope (kVertexArrayBytes) also takes blocks of 512 KiB to 1 MiB, each one whole
// advised huge page; a plain scope leaves them to malloc.
TEST(LargeBlocksOnHugePages, ScratchScopesTakeVertexSizedBlocks) {
  if (!LargeBlocksOnHugePages::Available()) GTEST_SKIP() << "sanitizer build or not Linux";
  std::vector<std::uint32_t> plain, scratch;
  {
    const LargeBlocksOnHugePages scope;
    plain.resize(700000 / 4);
  }
  {
    const LargeBlocksOnHugePages scope(kVertexArrayBytes);
    scratch.resize(700000 / 4);
    std::vector<char> small(400000);  // below kVertexArrayBytes: malloc's
    EXPECT_FALSE(Aligned(small.data()) && VmFlagsAt(small.data()).find(" hg") != std::string::npos);
  }
  EXPECT_FALSE(Aligned(plain.data()));
  ASSERT_TRUE(Aligned(scratch.data()));
  EXPECT_NE(VmFlagsAt(scratch.data()).find(" hg"), std::string::npos) << VmFlagsAt(scratch.data());
  for (std::size_t i = 0; i < scratch.size(); i += 1024) scratch[i] = static_cast<std::uint32_t>(i);
  EXPECT_EQ(scratch[1024 * 5], 1024u * 5);
}

}  // namespace
}  // namespace st
