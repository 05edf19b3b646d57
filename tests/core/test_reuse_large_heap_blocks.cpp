// Blocks of 32 to 64 MiB reuse heap memory (lib/core/reuse_large_heap_blocks.h).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

#include "core/reuse_large_heap_blocks.h"

namespace st {
namespace {

#if defined(__GLIBC__)
long MinorFaults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

// The page faults of allocating, writing and freeing a block of `bytes`.
long FaultsOfOneBlock(std::size_t bytes) {
  const long before = MinorFaults();
  char* p = static_cast<char*>(std::malloc(bytes));
  if (p == nullptr) return -1;
  std::memset(p, 1, bytes);
  std::free(p);
  return MinorFaults() - before;
}

TEST(ReuseLargeHeapBlocks, ASecondCostVolumeIsNotFaultedInAgain) {
  unsetenv("GLIBC_TUNABLES");  // (read at start-up; only our own check looks at it here)
  ASSERT_TRUE(ReuseLargeHeapBlocks());
  constexpr std::size_t kVolume = std::size_t{40} << 20;  // above glibc's 32 MiB ceiling
  const long pages = static_cast<long>(kVolume / 4096);
  const long first = FaultsOfOneBlock(kVolume);
  const long second = FaultsOfOneBlock(kVolume);
  ASSERT_GE(first, 0);
  ASSERT_GE(second, 0);
  // The first block is faulted in once (unless earlier tests left a heap that large); the
  // second reuses its pages. A fresh mapping would take one fault per 4 KiB page.
  EXPECT_LT(second, pages / 10) << "first " << first;
}

TEST(ReuseLargeHeapBlocks, KeepsTheUsersOwnChoice) {
  setenv("GLIBC_TUNABLES", "glibc.malloc.mmap_threshold=1048576", 1);
  EXPECT_FALSE(ReuseLargeHeapBlocks());
  setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=1048576", 1);
  EXPECT_FALSE(ReuseLargeHeapBlocks());
  unsetenv("GLIBC_TUNABLES");
  setenv("MALLOC_MMAP_THRESHOLD_", "1048576", 1);
  EXPECT_FALSE(ReuseLargeHeapBlocks());
  unsetenv("MALLOC_MMAP_THRESHOLD_");
}
#endif

}  // namespace
}  // namespace st
