// Threading policy (lib/core/parallel.h): the load-aware default thread count and the
// passive OpenMP waits every executable gets before the runtime starts.
#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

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

// Threads that compute are busy cores at once, before the 1-minute load average has seen
// them: with one spinning thread per core beside it, the default is one thread.
TEST(Parallel, DefaultSeesThreadsRunningNow) {
  const int procs = omp_get_num_procs();
  std::atomic<bool> stop{false};
  std::atomic<int> started{0};
  std::vector<std::thread> busy;
  for (int i = 0; i < procs; ++i)
    busy.emplace_back([&] {
      started.fetch_add(1);
      while (!stop.load(std::memory_order_relaxed)) {
      }
    });
  while (started.load() < procs) std::this_thread::yield();
  const int n = DefaultThreadCount();
  stop = true;
  for (std::thread& t : busy) t.join();
  EXPECT_EQ(n, 1) << procs << " threads spinning";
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
