// ReleaseMappedCode (lib/core/release_mapped_code.h): the resident pages of executable file
// mappings leave the resident set, read-only data mappings stay, and the contents are intact.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/release_mapped_code.h"

namespace st {
namespace {

// Rss (kB) of the mapping that starts at `start`, from /proc/self/smaps; -1 if not found.
long ResidentKb(const void* start) {
  std::ifstream smaps("/proc/self/smaps");
  char head[32];
  std::snprintf(head, sizeof head, "%lx-", reinterpret_cast<unsigned long>(start));
  std::string line;
  bool in = false;
  while (std::getline(smaps, line)) {
    if (line.rfind(head, 0) == 0) in = true;
    if (in && line.rfind("Rss:", 0) == 0) return std::stol(line.substr(4));
  }
  return -1;
}

struct Mapped {
  void* p = MAP_FAILED;
  std::size_t size = 0;
  ~Mapped() {
    if (p != MAP_FAILED) munmap(p, size);
  }
};

TEST(ReleaseMappedCode, DropsExecutablePagesOnlyAndKeepsTheirContents) {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE)), pages = 64;
  const auto dir =
      std::filesystem::temp_directory_path() / ("st_release_code_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string code = (dir / "libStReleaseTest_code.bin").string();
  const std::string data = (dir / "libStReleaseTest_data.bin").string();
  std::vector<std::uint8_t> bytes(page * pages);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 131 + 7);
  for (const std::string& path : {code, data}) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  }
  Mapped x, r;
  for (auto [m, path, prot] :
       {std::tuple{&x, code, PROT_READ | PROT_EXEC}, std::tuple{&r, data, PROT_READ}}) {
    const int fd = open(path.c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    m->size = bytes.size();
    m->p = mmap(nullptr, m->size, prot, MAP_PRIVATE, fd, 0);
    close(fd);
    if (m->p == MAP_FAILED) GTEST_SKIP() << "cannot map " << path << " (noexec?)";
  }
  auto sum = [&](const Mapped& m) {
    const volatile std::uint8_t* b = static_cast<const std::uint8_t*>(m.p);
    std::uint64_t s = 0;
    for (std::size_t i = 0; i < m.size; ++i) s = s * 31 + b[i];  // touches every page
    return s;
  };
  const std::uint64_t expect_x = sum(x), expect_r = sum(r);
  const long rx = ResidentKb(x.p), rr = ResidentKb(r.p);
  ASSERT_EQ(rx, static_cast<long>(bytes.size() / 1024));
  ASSERT_EQ(rr, static_cast<long>(bytes.size() / 1024));

  EXPECT_EQ(ReleaseMappedCode("/libStReleaseTest_"), bytes.size());  // the r-xp one only
  EXPECT_EQ(ResidentKb(x.p), 0);
  EXPECT_EQ(ResidentKb(r.p), rr);  // read-only data (relocated tables in a library): kept
  EXPECT_EQ(sum(x), expect_x);     // mapped back from the file on use
  EXPECT_EQ(sum(r), expect_r);
  EXPECT_EQ(ReleaseMappedCode("/no-such-library-mapped-here"), 0u);
  EXPECT_EQ(ReleaseMappedCode(""), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
