// Kill safety (issue 11): a bake SIGKILLed at any moment leaves the output path either
// absent or holding the complete previous file — never a partial one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "bake/read_baked.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t p = fork();
  if (p == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(STEREOTOON_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    execv(STEREOTOON_BINARY, argv.data());
    _exit(127);
  }
  return p;
}

TEST(KillSafety, OutputIsAbsentOrCompleteAfterSigkill) {
  const fs::path dir = test::MakeTempDir("kill");
  const fs::path out = dir / "spot.glb";
  const std::vector<std::string> args = {"bake", test::SharedMeshPath("spot.obj").string(), "-o",
                                         out.string(), "--drc", (dir / "spot.drc").string(),
                                         "--size", "256x256", "-q"};
  // A complete previous file, and how long a whole run takes on this machine.
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::RunBinary(args).code, 0);
  const auto run_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::steady_clock::now() - start)
                          .count();
  const std::string previous = test::ReadAll(out);
  ASSERT_TRUE(ReadBaked(previous, "previous").ok());

  // Kill new bakes at seeded random moments spread over a whole run, as long as the one above
  // took (a fixed range stopped fitting when the bake got faster: session 9's CI killed only 3
  // of 12 runs before their end with 0–1800 ms).
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(0, static_cast<int>(std::max<long long>(run_ms, 50)));
  int killed_before_end = 0;
  for (int round = 0; round < 12; ++round) {
    const pid_t p = Spawn(args);
    ASSERT_GT(p, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    kill(p, SIGKILL);
    int status = 0;
    waitpid(p, &status, 0);
    if (WIFSIGNALED(status)) ++killed_before_end;
    ASSERT_TRUE(fs::exists(out));  // the previous file is only ever replaced whole
    const std::string now = test::ReadAll(out);
    EXPECT_TRUE(ReadBaked(now, "after kill").ok()) << "round " << round;
    EXPECT_EQ(now, previous) << "round " << round;  // deterministic: same bytes either way
  }
  EXPECT_GT(killed_before_end, 3);
  // Temporary files of killed runs are the only leftovers, named .<file>.tmp.<pid>.<n>.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == "spot.glb" || n == "spot.drc" || n.rfind(".spot.", 0) == 0) << n;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
