#include "support/test_util.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace st::test {

namespace {
std::string Quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\'')
      r += "'\\''";
    else
      r += c;
  }
  return r + "'";
}
std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

CliResult RunBinary(const std::vector<std::string>& args) {
  auto dir = MakeTempDir("run");
  std::string cmd = Quote(STEREOTOON_BINARY);
  // Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::string once inlined.
  for (const auto& a : args) {
    cmd += ' ';
    cmd += Quote(a);
  }
  cmd += " >";
  cmd += Quote((dir / "out").string());
  cmd += " 2>";
  cmd += Quote((dir / "err").string());
  cmd += " </dev/null";
  int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = Slurp(dir / "out");
  r.err = Slurp(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

std::string ReadAll(const std::filesystem::path& path) {
  return Slurp(path);
}

double MaskCoveredWithin(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                         int w, int h, int radius, double empty) {
  std::size_t na = 0, hit = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!a[static_cast<std::size_t>(y) * w + x]) continue;
      ++na;
      bool found = false;
      for (int dy = -radius; dy <= radius && !found; ++dy)
        for (int dx = -radius; dx <= radius && !found; ++dx) {
          const int xx = x + dx, yy = y + dy;
          found =
              xx >= 0 && yy >= 0 && xx < w && yy < h && b[static_cast<std::size_t>(yy) * w + xx];
        }
      hit += found;
    }
  return na ? double(hit) / double(na) : empty;
}

std::filesystem::path DataPath(const std::string& name) {
  return std::filesystem::path(STEREOTOON_TEST_DATA) / name;
}

std::filesystem::path SharedMeshPath(const std::string& name) {
  const std::filesystem::path shared =
      std::getenv("STEREOTOON_SHARED_MESHES")
          ? std::filesystem::path(std::getenv("STEREOTOON_SHARED_MESHES")) / name
          : SharedPath("assets/meshes/" + name);
  if (std::filesystem::exists(shared)) return shared;
  // The repository's copies (byte-identical: tests/e2e/test_main_job.cpp checks Spot).
  const std::filesystem::path own = std::filesystem::path(STEREOTOON_SOURCE_DIR) / "assets" / name;
  if (name == "spot.obj" && std::filesystem::exists(own)) return own;
  return shared;
}

std::filesystem::path SharedPath(const std::string& relative) {
  if (const char* env = std::getenv("STEREOTOON_SHARED"))
    return std::filesystem::path(env) / relative;
  return std::filesystem::path(STEREOTOON_SOURCE_DIR) / ".." / "shared" / relative;
}

std::filesystem::path TexturedAssetPath(const std::string& name) {
  return DataPath("textured/" + name);
}

bool RunningInCi() {
  const char* ci = std::getenv("CI");
  return ci && (std::string(ci) == "true" || std::string(ci) == "1");
}

namespace {
// Temp folders of passing tests are removed; a failing test's folders stay for inspection
// (and every folder stays with STEREOTOON_KEEP_TEST_DIRS set). A folder made inside a test
// belongs to that test; one made outside any test (SetUpTestSuite, static fixtures) belongs
// to the program and is removed at its end when every test passed.
class TempDirCleaner : public ::testing::EmptyTestEventListener {
 public:
  static TempDirCleaner& Get() {
    static TempDirCleaner* cleaner = [] {
      auto* c = new TempDirCleaner;  // owned by gtest's listener list
      ::testing::UnitTest::GetInstance()->listeners().Append(c);
      return c;
    }();
    return *cleaner;
  }
  void Add(const std::filesystem::path& p, bool in_test) {
    (in_test ? test_dirs_ : program_dirs_).push_back(p);
  }

 private:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result()->Passed()) Remove(test_dirs_);
    test_dirs_.clear();
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    if (unit.Passed()) Remove(program_dirs_);
    program_dirs_.clear();
  }
  static void Remove(const std::vector<std::filesystem::path>& dirs) {
    if (std::getenv("STEREOTOON_KEEP_TEST_DIRS")) return;
    for (const auto& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
  std::vector<std::filesystem::path> test_dirs_, program_dirs_;
};
}  // namespace

std::filesystem::path MakeTempDir(const std::string& tag) {
  static std::mt19937_64 rng(std::random_device{}());
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  for (char& c : test)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  auto p = std::filesystem::temp_directory_path() /
           ("stereotoon_" + tag + "_" + test + "_" + std::to_string(::getpid()) + "_" +
            std::to_string(rng()));
  std::filesystem::create_directories(p);
  TempDirCleaner::Get().Add(p, info != nullptr);
  return p;
}

void WriteObj(const Mesh& m, const std::filesystem::path& path) {
  std::ofstream out(path);
  out.precision(9);
  for (const auto& p : m.positions) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : m.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

}  // namespace st::test
