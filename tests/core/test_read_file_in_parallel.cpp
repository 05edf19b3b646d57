// ReadFileInParallel (lib/core/atomic_file.h): ReadFileBytes' bytes and messages, whatever
// the thread count.
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "core/atomic_file.h"

namespace st {
namespace {

namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() /
         ("st_read_parallel_" + std::to_string(::getpid()) + "_" + name);
}

// Bytes that differ from block to block: a misplaced block shows.
std::string Pattern(std::size_t n) {
  std::string s(n, '\0');
  std::uint64_t x = 88172645463325252ull;
  for (std::size_t i = 0; i < n; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    s[i] = static_cast<char>(x);
  }
  return s;
}

TEST(ReadFileInParallel, SameBytesAsReadFileBytesForAnyThreadCount) {
  const int threads = omp_get_max_threads();
  for (const std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{4096}, kParallelReadBlockBytes * 2 - 1,
        kParallelReadBlockBytes * 5 + 12345}) {
    const fs::path p = TempPath("file");
    const std::string bytes = Pattern(n);
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(n));
    for (const int t : {1, 2, 3, 7}) {
      omp_set_num_threads(t);
      Result<FileBytes> got = ReadFileInParallel(p);
      ASSERT_TRUE(got.ok()) << got.status().message();
      ASSERT_EQ(got->size, n);
      EXPECT_TRUE(got->view() == bytes) << n << " bytes, " << t << " threads";
      Result<std::string> ref = ReadFileBytes(p);
      ASSERT_TRUE(ref.ok());
      EXPECT_TRUE(*ref == got->view());
    }
    fs::remove(p);
  }
  omp_set_num_threads(threads);
}

TEST(ReadFileInParallel, MessagesAreReadFileBytes) {
  const fs::path missing = TempPath("missing");
  Result<FileBytes> a = ReadFileInParallel(missing);
  Result<std::string> b = ReadFileBytes(missing);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), Code::kInvalidInput);
  EXPECT_EQ(a.status().message(), b.status().message());
  Result<FileBytes> d = ReadFileInParallel(fs::temp_directory_path());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().message(), ReadFileBytes(fs::temp_directory_path()).status().message());
}

TEST(ReadFileInParallel, ReadsAFifoToItsEnd) {
  const fs::path p = TempPath("fifo");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  const std::string bytes = Pattern(3 << 20);
  std::thread writer([&] { std::ofstream(p, std::ios::binary) << bytes; });
  Result<FileBytes> got = ReadFileInParallel(p);
  writer.join();
  fs::remove(p);
  ASSERT_TRUE(got.ok()) << got.status().message();
  EXPECT_TRUE(got->view() == bytes);
}

}  // namespace
}  // namespace st
