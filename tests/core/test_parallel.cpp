// Threading policy (lib/core/parallel.h): the load-aware default thread count and the
// passive OpenMP waits every executable gets before the runtime starts.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "core/parallel.h"

namespace st {
namespace {

TEST(Parallel, DefaultLeavesBusyCoresAlone) {
  EXPECT_EQ(ThreadsForLoad(2, 0.0), 2);   // idle machine: every core
  EXPECT_EQ(ThreadsForLoad(2, 0.4), 2);
  EXPECT_EQ(ThreadsForLoad(2, 0.6), 1);   // one core busy elsewhere
  EXPECT_EQ(ThreadsForLoad(2, 17.0), 1);  // oversubscribed: never more than one
  EXPECT_EQ(ThreadsForLoad(8, 3.2), 5);
  EXPECT_EQ(ThreadsForLoad(1, 0.0), 1);
  EXPECT_EQ(ThreadsForLoad(4, -1.0), 4);  // unreadable load: treated as idle
  EXPECT_GE(DefaultThreadCount(), 1);
}

std::string Capture(const std::string& cmd) {
  std::string out;
  if (std::FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf;
    while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
    pclose(p);
  }
  return out;
}

// libgomp fixes its wait policy in its own constructor, before main: the binary must have
// chosen passive waits by then (spin count 0), without the user's environment saying so,
// and a policy the user does set must win.
TEST(Parallel, BinaryWaitsPassivelyUnlessTheUserChooses) {
  const std::string bin = STEREOTOON_BINARY;
  const std::string plain =
      Capture("env -u OMP_WAIT_POLICY OMP_DISPLAY_ENV=verbose '" + bin + "' --version 2>&1");
  EXPECT_NE(plain.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << plain;
  const std::string active =
      Capture("env OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose '" + bin + "' --version 2>&1");
  EXPECT_NE(active.find("OMP_WAIT_POLICY = 'ACTIVE'"), std::string::npos) << active;
  EXPECT_EQ(active.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << active;
}

}  // namespace
}  // namespace st
