// core/huge_pages.h: the advised range is the whole 2 MiB pages inside the buffer, never a
// byte outside it (the resident size must stay the buffer's), and advising changes no byte.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "core/huge_pages.h"

namespace st {
namespace {

TEST(HugePages, RangeIsTheWholeHugePagesInsideTheBuffer) {
  const std::uintptr_t H = kHugePageBytes;
  auto range = [](std::uintptr_t a, std::size_t n) {
    return HugePageRange(reinterpret_cast<const void*>(a), n);
  };
  EXPECT_EQ(range(4 * H, 3 * H), std::make_pair(4 * H, 7 * H));                // aligned
  EXPECT_EQ(range(4 * H + 1, 3 * H), std::make_pair(5 * H, 7 * H));            // start rounds up
  EXPECT_EQ(range(4 * H, 3 * H - 1), std::make_pair(4 * H, 6 * H));            // end rounds down
  EXPECT_EQ(range(4 * H + 4096, 2 * H - 8192), std::make_pair(5 * H, 5 * H));  // none inside
  const auto [b, e] = range(4 * H + 16, H);
  EXPECT_GE(b, e);  // smaller than a huge page: nothing to advise
  for (std::uintptr_t a : {H + 7, 3 * H - 1, 9 * H + 12345})
    for (std::size_t n : {std::size_t{1}, H, 5 * H + 3}) {
      const auto [lo, hi] = range(a, n);
      if (hi <= lo) continue;
      EXPECT_GE(lo, a);
      EXPECT_LE(hi, a + n);
      EXPECT_EQ(lo % H, 0u);
      EXPECT_EQ(hi % H, 0u);
    }
}

TEST(HugePages, AdvisingKeepsTheBytes) {
  const std::size_t n = 5 * kHugePageBytes + 123;
  std::unique_ptr<unsigned char[]> p(new unsigned char[n]);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<unsigned char>(i * 7);
  AdviseHugePages(p.get(), n);
  AdviseHugePages(p.get() + 1, 10);  // tiny and unaligned: a no-op
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(p[i], static_cast<unsigned char>(i * 7)) << i;
}

}  // namespace
}  // namespace st
