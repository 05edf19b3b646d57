// Never losing or corrupting the user's files (issue 25; docs/robustness.md "Never losing a
// file" and "Fault injection"). Every case runs the real binary (or the CLI in process where
// no process property matters) on tiny meshes, so the suite stays within a few seconds:
// outputs over inputs, batch collisions and --keep-tree, the verified cache (corrupt entries,
// LRU cap, unwritable folder, concurrent fills), the file-size limit and a full file system,
// stale temporary files, concurrent writers of one destination, read errors in the middle of
// an input and FIFOs, and SIGKILL at random points of a batch followed by a rerun.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "bake/read_baked.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

using test::WriteObj;

void WriteOff(const Mesh& m, const fs::path& path) {
  std::ofstream out(path);
  out.precision(9);
  out << "OFF\n" << m.positions.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& p : m.positions) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

struct SpawnOptions {
  std::vector<std::string> env;      // NAME=VALUE added to the child's environment
  std::uint64_t file_size_limit = 0;  // RLIMIT_FSIZE (bytes), 0 = unchanged
  bool own_group = false;             // setpgid(0, 0): killpg reaches its children too
  fs::path out, err;                  // stdout / stderr files ("" = /dev/null)
};

pid_t Spawn(const std::vector<std::string>& args, const SpawnOptions& o = {}) {
  const pid_t p = fork();
  if (p == 0) {
    if (o.own_group) setpgid(0, 0);
    for (const std::string& e : o.env) putenv(const_cast<char*>(e.c_str()));
    if (o.file_size_limit > 0) {
      struct rlimit rl = {o.file_size_limit, o.file_size_limit};
      setrlimit(RLIMIT_FSIZE, &rl);
    }
    const int in = open("/dev/null", O_RDONLY);
    dup2(in, 0);
    const int out = open(o.out.empty() ? "/dev/null" : o.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(o.err.empty() ? "/dev/null" : o.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(STEREOTOON_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(STEREOTOON_BINARY, argv.data());
    _exit(127);
  }
  return p;
}

struct Ran {
  int code = -1;    // exit code
  int signal = 0;   // or the signal that killed it
  std::string err;  // stderr
};

Ran Wait(pid_t p, const fs::path& err = {}) {
  int status = 0;
  waitpid(p, &status, 0);
  Ran r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  if (!err.empty()) r.err = test::ReadAll(err);
  return r;
}

// Every name under `dir` (recursively) that looks like a temporary file of WriteFileAtomic.
std::vector<std::string> TempFiles(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      found.push_back(e.path().string());
  return found;
}

std::vector<fs::path> CacheEntries(const fs::path& cache) {
  std::vector<fs::path> found;
  std::error_code ec;
  if (!fs::exists(cache, ec)) return found;
  for (const auto& e : fs::recursive_directory_iterator(cache))
    if (e.path().extension() == ".bake") found.push_back(e.path());
  std::sort(found.begin(), found.end());
  return found;
}

// Equality of two files' bytes without printing them (they are binary).
::testing::AssertionResult SameBytes(const fs::path& a, const fs::path& b) {
  const std::string x = test::ReadAll(a), y = test::ReadAll(b);
  if (x == y && !x.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " (" << x.size() << " bytes) and " << b << " ("
                                       << y.size() << " bytes) differ or are empty";
}
::testing::AssertionResult BytesAre(const fs::path& a, const std::string& expected) {
  const std::string x = test::ReadAll(a);
  if (x == expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " has " << x.size() << " bytes, not the expected "
                                       << expected.size() << " (or they differ)";
}

// A write refused by the file system (`reason`: the OS's words): exit 4 with the path and the
// reason on stderr, the previous file as it was, no temporary file left beside it.
void ExpectRefusedWriteKeptThePreviousFile(const Ran& r, const fs::path& out,
                                           const std::string& previous, const char* reason) {
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_TRUE(BytesAre(out, previous));
  EXPECT_TRUE(TempFiles(out.parent_path()).empty());
}

std::string HostName() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

class FileSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::MakeTempDir("safety");
    mesh_ = dir_ / "m.obj";
    WriteObj(test::Icosphere(1.0, 2), mesh_);
  }
  void TearDown() override {
    if (!mounted_.empty()) umount2(mounted_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
  }
  // A fast bake: 64² analysis, quiet.
  std::vector<std::string> Bake(const fs::path& mesh, const fs::path& out,
                                std::vector<std::string> extra = {}) const {
    std::vector<std::string> a = {"bake", mesh.string(), "-o", out.string(), "--size", "64x64", "-q"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  Ran RunBin(const std::vector<std::string>& args, SpawnOptions o = {}) {
    o.err = dir_ / "stderr.txt";
    return Wait(Spawn(args, o), o.err);
  }
  fs::path dir_, mesh_, mounted_;
};

TEST_F(FileSafety, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  const std::string before = test::ReadAll(mesh_);
  const fs::path views = dir_ / "views.json";
  std::ofstream(views) << R"({ "keyframes": [ { "eye": [0, 0, 3], "target": [0, 0, 0] } ] })";
  const std::string views_before = test::ReadAll(views);
  fs::create_directories(dir_ / "sub");
  fs::create_symlink(mesh_, dir_ / "link.glb");
  fs::create_hard_link(mesh_, dir_ / "hard.glb");
  const fs::path ok = dir_ / "ok.glb";
  struct Case {
    std::vector<std::string> extra;
    std::string output;  // the path the message must name
  };
  const std::string m = mesh_.string();
  const std::vector<Case> cases = {
      {{"-o", m}, m},
      {{"-o", (dir_ / "sub" / ".." / "m.obj").string()}, "m.obj"},
      {{"-o", (dir_ / "link.glb").string()}, "link.glb"},
      {{"-o", (dir_ / "hard.glb").string()}, "hard.glb"},
      {{"-o", ok.string(), "--drc", m}, m},
      {{"-o", ok.string(), "--report", m}, m},
      {{"-o", ok.string(), "--depfile", m}, m},
      {{"-o", views.string(), "--views", views.string()}, "views.json"},
      {{"-o", ok.string(), "--drc", ok.string()}, "ok.glb"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"bake", m, "--size", "64x64"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto t0 = std::chrono::steady_clock::now();
    const test::CliResult r = test::RunCli(args);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 1) << c.extra[1] << "\n" << r.err;
    EXPECT_NE(r.err.find(c.output), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
    EXPECT_LT(s, 5.0) << "refused before any work";  // generous: a bake would still pass
    EXPECT_EQ(test::ReadAll(mesh_), before);
    EXPECT_EQ(test::ReadAll(views), views_before);
    EXPECT_FALSE(fs::exists(ok));
  }
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.glb"));

  // The other commands that write files check the same.
  ASSERT_EQ(test::RunCli(Bake(mesh_, ok)).code, 0);
  const std::string baked = test::ReadAll(ok);
  test::CliResult r = test::RunCli({"render", ok.string(), "-o", ok.string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 1) << r.err;
  r = test::RunCli({"curvature", m, "--csv", m});
  EXPECT_EQ(r.code, 1) << r.err;
  r = test::RunCli({"verify", ok.string(), "--report", ok.string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(BytesAre(ok, baked));
  EXPECT_EQ(test::ReadAll(mesh_), before);
}

TEST_F(FileSafety, BatchCollisionsAreRefusedListingEveryOneUnlessKeepTree) {
  for (const char* d : {"a", "b"}) fs::create_directories(dir_ / d);
  WriteObj(test::Icosphere(1.0, 1), dir_ / "a" / "m.obj");
  WriteObj(test::Ellipsoid(1.0, 0.8, 0.6, 2), dir_ / "b" / "m.obj");
  WriteOff(test::Icosphere(1.0, 2), dir_ / "b" / "m.off");
  WriteObj(test::Ellipsoid(0.6, 1.0, 0.8, 1), dir_ / "a" / "n.obj");
  WriteObj(test::Ellipsoid(0.8, 0.6, 1.0, 1), dir_ / "b" / "n.obj");
  auto p = [&](const char* rel) { return (dir_ / rel).string(); };
  const fs::path out = dir_ / "out";
  test::CliResult r = test::RunCli({"bake", p("a/m.obj"), p("b/m.obj"), p("b/m.off"), p("a/n.obj"),
                                    p("b/n.obj"), "--out-dir", out.string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("2 output names"), std::string::npos) << r.err;
  for (const char* name : {"a/m.obj", "b/m.obj", "b/m.off", "a/n.obj", "b/n.obj"})
    EXPECT_NE(r.err.find(p(name)), std::string::npos) << name << "\n" << r.err;
  EXPECT_NE(r.err.find((out / "m.glb").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find((out / "n.glb").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--keep-tree"), std::string::npos) << r.err;
  EXPECT_TRUE(TempFiles(out).empty());
  EXPECT_FALSE(fs::exists(out / "m.glb"));

  // --keep-tree mirrors the folders under --out-dir: nothing collides, nothing is lost.
  r = test::RunCli({"bake", p("a/m.obj"), p("b/m.obj"), p("a/n.obj"), p("b/n.obj"), "--out-dir",
                    out.string(), "--size", "64x64", "--keep-tree", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"a/m.glb", "b/m.glb", "a/n.glb", "b/n.glb"})
    EXPECT_TRUE(ReadBakedFile(out / name).ok()) << name;
  EXPECT_FALSE(SameBytes(out / "a/m.glb", out / "b/m.glb"));
  // The same folder still collides (m.obj and m.off): refused, even with --keep-tree.
  r = test::RunCli({"bake", p("b/m.obj"), p("b/m.off"), "--out-dir", (dir_ / "out2").string(),
                    "--keep-tree", "--size", "64x64"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out2" / "m.glb"));
}

TEST_F(FileSafety, ABadCacheEntryIsReportedRemovedAndRecomputed) {
  const fs::path out = dir_ / "out.glb", cache = dir_ / "cache";
  ASSERT_EQ(RunBin(Bake(mesh_, out, {"--cache", cache.string()})).code, 0);
  const std::string reference = test::ReadAll(out);
  ASSERT_TRUE(ReadBaked(reference, "reference").ok());
  const std::vector<fs::path> entries = CacheEntries(cache);
  ASSERT_EQ(entries.size(), 1u);
  const fs::path entry = entries[0];
  const std::string good = test::ReadAll(entry);
  ASSERT_GT(good.size(), 2000u);

  struct Damage {
    const char* what;
    std::string bytes;
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x20;
  const std::vector<Damage> damages = {{"truncated to 1000 bytes", good.substr(0, 1000)},
                                       {"one byte flipped", flipped},
                                       {"empty", ""}};
  for (const Damage& d : damages) {
    std::ofstream(entry, std::ios::binary | std::ios::trunc) << d.bytes;
    fs::remove(out);
    const fs::path report = dir_ / "r.json";
    const Ran r = RunBin(
        {"bake", mesh_.string(), "-o", out.string(), "--size", "64x64", "--cache", cache.string(),
         "--report", report.string()});
    ASSERT_EQ(r.code, 0) << d.what << ": " << r.err;
    EXPECT_NE(r.err.find("warning: cache entry"), std::string::npos) << d.what << ": " << r.err;
    EXPECT_NE(r.err.find("removed"), std::string::npos) << d.what << ": " << r.err;
    EXPECT_TRUE(BytesAre(out, reference)) << d.what;
    EXPECT_EQ(nlohmann::json::parse(test::ReadAll(report))["inputs"][0]["cache"], "miss");
    // Stored again (its report part carries the objective's timings, so not byte-equal).
    EXPECT_TRUE(fs::exists(entry)) << d.what << ": the entry is stored again";
  }
  // And the repaired entry serves.
  const Ran hit = RunBin(
      {"bake", mesh_.string(), "-o", out.string(), "--size", "64x64", "--cache", cache.string()});
  ASSERT_EQ(hit.code, 0);
  EXPECT_NE(hit.err.find("cache hit"), std::string::npos) << hit.err;
  EXPECT_TRUE(BytesAre(out, reference));
}

TEST_F(FileSafety, CacheSizeCapEvictsTheLeastRecentlyUsed) {
  const fs::path cache = dir_ / "cache";
  std::vector<fs::path> meshes = {dir_ / "a.obj", dir_ / "b.obj", dir_ / "c.obj"};
  WriteObj(test::Ellipsoid(1.0, 0.8, 0.6, 2), meshes[0]);
  WriteObj(test::Ellipsoid(0.6, 1.0, 0.8, 2), meshes[1]);
  WriteObj(test::Ellipsoid(0.8, 0.6, 1.0, 2), meshes[2]);
  std::vector<std::string> keys;
  for (const fs::path& m : meshes) {
    test::CliResult r = test::RunCli(Bake(m, dir_ / "x.glb", {"--cache", cache.string(), "--cache-key"}));
    ASSERT_EQ(r.code, 0) << r.err;
    keys.push_back(r.out.substr(0, 64));
  }
  auto entry = [&](int i) { return cache / keys[i].substr(0, 2) / (keys[i] + ".bake"); };
  auto bake = [&](int i, std::vector<std::string> extra = {}) {
    extra.insert(extra.begin(), {"--cache", cache.string()});
    const Ran r = RunBin(Bake(meshes[i], dir_ / "x.glb", extra));
    ASSERT_EQ(r.code, 0) << r.err;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // distinct file times
  };
  bake(0);
  bake(1);
  ASSERT_TRUE(fs::exists(entry(0)) && fs::exists(entry(1)));
  const std::uint64_t size = fs::file_size(entry(0)) + fs::file_size(entry(1));
  bake(0);  // a hit: a is now more recently used than b
  // c's entry size, from a bake into another cache (entries differ in size: their reports list
  // each keyframe's candidates): the cap then needs b evicted, and a and c fit.
  const fs::path other = dir_ / "other_cache";
  {
    const Ran r = RunBin(Bake(meshes[2], dir_ / "y.glb", {"--cache", other.string()}));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::uint64_t size_c =
      fs::file_size(other / keys[2].substr(0, 2) / (keys[2] + ".bake"));
  const std::uint64_t cap = fs::file_size(entry(0)) + size_c + fs::file_size(entry(1)) / 2;
  ASSERT_LT(cap, size + size_c);
  bake(2, {"--cache-max-bytes", std::to_string(cap)});
  EXPECT_TRUE(fs::exists(entry(0)));
  EXPECT_FALSE(fs::exists(entry(1))) << "the least recently used entry is evicted";
  EXPECT_TRUE(fs::exists(entry(2)));
  std::uint64_t total = 0;
  for (const fs::path& e : CacheEntries(cache)) total += fs::file_size(e);
  EXPECT_LE(total, cap);
  EXPECT_EQ(test::RunCli({"bake", meshes[0].string(), "-o", "x.glb", "--cache-max-bytes", "10"}).code, 1)
      << "a cap without a cache is a usage error";
}

TEST_F(FileSafety, AnUnwritableCacheFolderWarnsAndBakesUncached) {
  std::ofstream(dir_ / "file") << "not a folder";
  const fs::path out = dir_ / "out.glb";
  const Ran r = RunBin({"bake", mesh_.string(), "-o", out.string(), "--size", "64x64", "--cache",
                        (dir_ / "file" / "cache").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: not cached"), std::string::npos) << r.err;
  EXPECT_TRUE(ReadBakedFile(out).ok());
}

TEST_F(FileSafety, FileSizeLimitIsExit4WithPathAndReasonAndKeepsThePreviousFile) {
  const fs::path out = dir_ / "out.glb";
  ASSERT_EQ(RunBin(Bake(mesh_, out)).code, 0);
  const std::string previous = test::ReadAll(out);
  SpawnOptions o;
  o.file_size_limit = 4096;  // smaller than any bake
  const Ran r = RunBin(Bake(mesh_, out, {"--no-draco"}), o);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << " (SIGXFSZ must be ignored)";
  ExpectRefusedWriteKeptThePreviousFile(r, out, previous, "File too large");
}

// The curvature CSV is streamed (formatted blocks appended as they are done): a write that
// fails after the first blocks still leaves the previous file and no temporary file.
TEST_F(FileSafety, StreamedCurvatureCsvOverTheFileSizeLimitKeepsThePreviousFile) {
  const fs::path big = dir_ / "big.obj", out = dir_ / "k.csv";
  WriteObj(test::Icosphere(1.0, 6), big);  // 40962 vertices: 6 blocks of 8192 rows
  ASSERT_EQ(RunBin({"curvature", mesh_.string(), "--csv", out.string(), "-q"}).code, 0);
  const std::string previous = test::ReadAll(out);
  SpawnOptions o;
  o.file_size_limit = 3 << 20;  // past the first block (~1.8 MB), short of the whole (~9 MB)
  const Ran r = RunBin({"curvature", big.string(), "--csv", out.string(), "-q"}, o);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << " (SIGXFSZ must be ignored)";
  ExpectRefusedWriteKeptThePreviousFile(r, out, previous, "File too large");
}

// libOSMesa is opened on first render (lib/gl/osmesa_library.h): without it a bake fails with
// a processing error naming the library and the package, writes nothing, and commands that
// do not render still work.
TEST_F(FileSafety, WithoutLibOsMesaOnlyRenderingFailsAndSaysWhatToInstall) {
  SpawnOptions o;
  o.env = {std::string("LD_PRELOAD=") + STEREOTOON_FAULT_SHIM, "ST_FAULT=no-osmesa"};
  const fs::path out = dir_ / "out.glb";
  const Ran bake = RunBin(Bake(mesh_, out), o);
  EXPECT_EQ(bake.code, 3) << bake.err;
  EXPECT_NE(bake.err.find("cannot load libOSMesa"), std::string::npos) << bake.err;
  EXPECT_NE(bake.err.find("libosmesa6"), std::string::npos) << bake.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(TempFiles(dir_).empty());
  const Ran curvature =
      RunBin({"curvature", mesh_.string(), "--csv", (dir_ / "k.csv").string(), "-q"}, o);
  EXPECT_EQ(curvature.code, 0) << curvature.err;
  EXPECT_TRUE(fs::exists(dir_ / "k.csv"));
  EXPECT_EQ(RunBin({"inspect", mesh_.string()}, o).code, 0);
}

TEST_F(FileSafety, FullFileSystemIsExit4AndKeepsThePreviousFile) {
  // A 256 KiB tmpfs where the test may mount one (root); otherwise RLIMIT_FSIZE, which is how
  // a full quota looks to many programs.
  const fs::path mnt = dir_ / "small";
  fs::create_directories(mnt);
  const bool have_fs = mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") == 0;
  if (have_fs) mounted_ = mnt;
  const fs::path out = (have_fs ? mnt : dir_) / "out.glb";
  ASSERT_EQ(RunBin(Bake(mesh_, out)).code, 0);
  const std::string previous = test::ReadAll(out);
  const fs::path big = dir_ / "big.obj";
  WriteObj(test::Icosphere(1.0, 5), big);  // 20480 triangles: > 256 KiB uncompressed
  SpawnOptions o;
  if (!have_fs) o.file_size_limit = 64 * 1024;
  const Ran r = RunBin(Bake(big, out, {"--no-draco"}), o);
  ExpectRefusedWriteKeptThePreviousFile(r, out, previous,
                                        have_fs ? "No space left on device" : "File too large");
  if (!have_fs) std::printf("no tmpfs (not root): RLIMIT_FSIZE stood in for a full disk\n");
}

TEST_F(FileSafety, StaleTempFilesOfDeadProcessesAreRemovedByTheNextWrite) {
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string host = HostName(), d = std::to_string(dead), me = std::to_string(getpid());
  const std::vector<std::string> stale = {".out.glb.tmp." + host + "." + d + ".0",
                                          ".out.glb.tmp." + d + ".1"};  // older versions' name
  const std::vector<std::string> kept = {
      ".out.glb.tmp." + host + "." + me + ".2",       // a live writer
      ".out.glb.tmp.other-host.example." + d + ".3",  // another machine's (network FS)
      ".other.glb.tmp." + host + "." + d + ".0"};     // another destination
  for (const auto& n : stale) std::ofstream(dir_ / n) << "partial";
  for (const auto& n : kept) std::ofstream(dir_ / n) << "partial";
  ASSERT_EQ(RunBin(Bake(mesh_, dir_ / "out.glb")).code, 0);
  for (const auto& n : stale) EXPECT_FALSE(fs::exists(dir_ / n)) << n;
  for (const auto& n : kept) EXPECT_TRUE(fs::exists(dir_ / n)) << n;
}

TEST_F(FileSafety, ConcurrentWritersNeverProduceAMixedFile) {
  const std::vector<std::string> thresholds = {"0.35", "0.45", "0.55"};
  std::set<std::string> complete;
  for (const std::string& t : thresholds) {
    const fs::path ref = dir_ / ("ref" + t + ".glb");
    ASSERT_EQ(RunBin(Bake(mesh_, ref, {"--threshold", t, "--no-draco"})).code, 0);
    complete.insert(test::ReadAll(ref));
  }
  ASSERT_EQ(complete.size(), thresholds.size());
  const fs::path out = dir_ / "out.glb";
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, mixed{0};
  std::thread reader([&] {
    while (!done) {
      const std::string now = test::ReadAll(out);
      if (now.empty()) continue;  // not written yet
      ++reads;
      if (!complete.count(now)) ++mixed;
    }
  });
  for (int round = 0; round < 3; ++round) {
    std::vector<pid_t> writers;
    for (const std::string& t : thresholds)
      writers.push_back(Spawn(Bake(mesh_, out, {"--threshold", t, "--no-draco"})));
    for (pid_t p : writers) EXPECT_EQ(Wait(p).code, 0);
  }
  done = true;
  reader.join();
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(mixed.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_TRUE(TempFiles(dir_).empty());

  // Several processes filling one cache key at once: every output complete, the entry valid.
  const fs::path cache = dir_ / "cache";
  std::vector<pid_t> fillers;
  for (int i = 0; i < 3; ++i)
    fillers.push_back(Spawn(Bake(mesh_, dir_ / ("fill" + std::to_string(i) + ".glb"),
                                 {"--cache", cache.string(), "--threshold", "0.45", "--no-draco"})));
  for (pid_t p : fillers) EXPECT_EQ(Wait(p).code, 0);
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(SameBytes(dir_ / ("fill" + std::to_string(i) + ".glb"), dir_ / "ref0.45.glb"));
  const Ran hit = RunBin(Bake(mesh_, dir_ / "again.glb",
                              {"--cache", cache.string(), "--threshold", "0.45", "--no-draco",
                               "--report", (dir_ / "hit.json").string()}));
  EXPECT_EQ(hit.code, 0) << hit.err;
  EXPECT_EQ(nlohmann::json::parse(test::ReadAll(dir_ / "hit.json"))["inputs"][0]["cache"], "hit");
  EXPECT_TRUE(SameBytes(dir_ / "again.glb", dir_ / "ref0.45.glb"));
}

TEST_F(FileSafety, AReadErrorInTheMiddleOfAnInputIsExit2NamingTheFile) {
  const fs::path big = dir_ / "big.obj";  // > 256 KiB: several reads
  WriteObj(test::Icosphere(1.0, 5), big);
  ASSERT_GT(fs::file_size(big), 600u * 1024);
  const std::string canonical = fs::canonical(big).string();
  const std::string original = test::ReadAll(big);
  const fs::path out = dir_ / "out.glb";
  struct Fault {
    const char* name;
    const char* message;
  };
  for (const Fault& f : {Fault{"eio", "Input/output error"},
                         Fault{"shrink", "changed while it was read"}}) {
    std::ofstream(big, std::ios::binary | std::ios::trunc) << original;
    SpawnOptions o;
    o.env = {std::string("LD_PRELOAD=") + STEREOTOON_FAULT_SHIM, "ST_FAULT=" + std::string(f.name),
             "ST_FAULT_PATH=" + canonical};
    const Ran r = RunBin(Bake(big, out), o);
    EXPECT_EQ(r.code, 2) << f.name << ": " << r.err;
    EXPECT_NE(r.err.find(big.string()), std::string::npos) << f.name << ": " << r.err;
    EXPECT_NE(r.err.find(f.message), std::string::npos) << f.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << f.name;
    EXPECT_TRUE(TempFiles(dir_).empty()) << f.name;
  }

  // A FIFO (a pipe from another program) is read to its end.
  const fs::path fifo = dir_ / "pipe.obj";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  const std::string sphere = test::ReadAll(mesh_);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << sphere; });
  const Ran r = RunBin(Bake(fifo, out));
  writer.join();
  EXPECT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(RunBin(Bake(mesh_, dir_ / "direct.glb")).code, 0);
  EXPECT_TRUE(SameBytes(out, dir_ / "direct.glb"));
}

TEST_F(FileSafety, SigkillAnywhereInABatchThenARerunGivesTheSameBytes) {
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) {
    const fs::path m = dir_ / ("in" + std::to_string(i) + ".obj");
    WriteObj(test::Ellipsoid(1.0, 0.6 + 0.15 * i, 0.8, 2), m);
    inputs.push_back(m.string());
  }
  auto batch = [&](const fs::path& out, const fs::path& cache) {
    std::vector<std::string> a = {"bake"};
    a.insert(a.end(), inputs.begin(), inputs.end());
    a.insert(a.end(), {"--out-dir", out.string(), "--write-drc", "-j", "2", "--size", "64x64",
                       "--cache", cache.string(), "--report", (out / "report.json").string(), "-q"});
    return a;
  };
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(RunBin(batch(dir_ / "ref", dir_ / "ref_cache")).code, 0);
  const int full_ms = static_cast<int>(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());

  std::mt19937 rng(2025);
  std::uniform_int_distribution<int> delay(0, std::max(50, full_ms));
  const fs::path out = dir_ / "out", cache = dir_ / "cache";
  fs::create_directories(out);
  // A run that finishes before its kill fills the cache, and every later run would then be too
  // fast to kill: such a round starts the next one from nothing (outputs and cache removed), so
  // the kills keep landing in the middle of real work however loaded the machine is.
  int killed = 0;
  for (int round = 0; round < 16 && killed < 4; ++round) {
    SpawnOptions o;
    o.own_group = true;
    const pid_t p = Spawn(batch(out, cache), o);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay(rng)));
    killpg(p, SIGKILL);
    const bool was_killed = Wait(p).signal == SIGKILL;
    // Every output present is complete (the previous file or none).
    for (const auto& e : fs::directory_iterator(out)) {
      if (e.path().extension() == ".glb") {
        EXPECT_TRUE(ReadBakedFile(e.path()).ok()) << e.path() << " after round " << round;
      }
    }
    if (was_killed) {
      ++killed;
    } else {
      fs::remove_all(out);
      fs::remove_all(cache);
      fs::create_directories(out);
    }
  }
  EXPECT_GE(killed, 3);
  const Ran rerun = RunBin(batch(out, cache));
  ASSERT_EQ(rerun.code, 0) << rerun.err;
  for (int i = 0; i < 3; ++i)
    for (const char* ext : {".glb", ".drc"}) {
      const std::string name = "in" + std::to_string(i) + ext;
      EXPECT_TRUE(SameBytes(out / name, dir_ / "ref" / name));
    }
  // The rerun cleared what the killed runs left behind (no live process owns them).
  EXPECT_TRUE(TempFiles(out).empty()) << TempFiles(out).front();
  EXPECT_TRUE(TempFiles(cache).empty()) << TempFiles(cache).front();
}

}  // namespace
}  // namespace st
