#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace st {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

// Unique within the process (counter) and across processes (pid), so concurrent
// writers of the same destination never share a temporary file.
std::filesystem::path TempPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Built with append(): GCC 12 at -O3 warns falsely (-Wrestrict) on a chain of operator+.
  std::string name(".");
  name.append(path.filename().string());
  name.append(".tmp.");
  name.append(std::to_string(::getpid()));
  name.append(".");
  name.append(std::to_string(counter.fetch_add(1)));
  return path.parent_path() / name;
}

}  // namespace

Status WriteFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  if (path.empty()) return OutputError("output path is empty: give a file name");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return OutputError(path.string() + ": is a directory, not a file: give a file name");
  }
  const std::filesystem::path tmp = TempPathFor(path);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    return OutputError(path.string() + ": cannot create output file (" + ErrnoText() +
                       "): check that the folder exists and is writable");
  }
  const std::uint8_t* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::string err = ErrnoText();
      ::close(fd);
      ::unlink(tmp.c_str());
      return OutputError(path.string() + ": write failed (" + err + ")");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::string err = ErrnoText();
    ::unlink(tmp.c_str());
    return OutputError(path.string() + ": flushing the output failed (" + err + ")");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    std::string err = ErrnoText();
    ::unlink(tmp.c_str());
    return OutputError(path.string() + ": cannot move the finished file into place (" + err + ")");
  }
  return Status::Ok();
}

Status WriteFileAtomic(const std::filesystem::path& path, std::string_view text) {
  return WriteFileAtomic(
      path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

Result<std::string> ReadFileBytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return InvalidInput(path.string() + ": no such file: check the path");
  }
  if (std::filesystem::is_directory(path, ec)) {
    return InvalidInput(path.string() + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return InvalidInput(path.string() + ": cannot open for reading (" + ErrnoText() + ")");
  std::string data;
  in.seekg(0, std::ios::end);
  std::streamoff size = in.tellg();
  if (size < 0) return InvalidInput(path.string() + ": cannot determine the file size");
  data.resize(static_cast<size_t>(size));
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(data.data(), size)) {
    return InvalidInput(path.string() + ": read failed");
  }
  return data;
}

}  // namespace st
