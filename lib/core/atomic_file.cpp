#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/huge_pages.h"

namespace st {
namespace fs = std::filesystem;
namespace {

std::string ErrnoText(int e) {
  return std::strerror(e);
}

// What a user can do about a failed write.
std::string WriteAdvice(int e) {
  switch (e) {
    case ENOSPC:
      return ": the file system is full: free space or write elsewhere";
    case EDQUOT:
      return ": the disk quota is exhausted: free space or write elsewhere";
    case EFBIG:
      return ": the file-size limit was reached (ulimit -f, quota): raise it or write elsewhere";
    case EACCES:
    case EPERM:
    case EROFS:
      return ": the folder is not writable: check its permissions or write elsewhere";
    case ENOENT:
    case ENOTDIR:
      return ": the folder does not exist: create it first";
    default:
      return "";
  }
}

const std::string& HostName() {
  static const std::string host = [] {
    char buf[256] = {0};
    if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == 0) return std::string("localhost");
    std::string h(buf);
    for (char& c : h)
      if (c == '/' || c == '\\') c = '_';
    return h;
  }();
  return host;
}

// A process that has exited, or that only survives as a zombie.
bool ProcessGone(long pid) {
  if (pid <= 0) return false;
  if (pid == static_cast<long>(::getpid())) return false;
  if (::kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size()) return false;
  const char state = line[close + 2];
  return state == 'Z' || state == 'X';
}

bool AllDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// The pid of a temporary name's suffix "<host>.<pid>.<n>" (or "<pid>.<n>" of older
// versions) when its host is ours, else -1.
long LocalWriterPid(std::string_view suffix) {
  const std::size_t last = suffix.rfind('.');
  if (last == std::string_view::npos || !AllDigits(suffix.substr(last + 1))) return -1;
  const std::string_view head = suffix.substr(0, last);
  const std::size_t dot = head.rfind('.');
  const std::string_view pid = dot == std::string_view::npos ? head : head.substr(dot + 1);
  const std::string_view host = dot == std::string_view::npos ? "" : head.substr(0, dot);
  if (!AllDigits(pid) || pid.size() > 9) return -1;
  if (!host.empty() && host != HostName()) return -1;
  return std::stol(std::string(pid));
}

void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // best effort: some file systems refuse fsync on folders
  ::close(fd);
}

}  // namespace

fs::path TempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  // Built with append(): GCC 12 at -O3 warns falsely (-Wrestrict) on a chain of operator+.
  std::string name(".");
  name.append(path.filename().string());
  name.append(".tmp.");
  name.append(HostName());
  name.append(".");
  name.append(std::to_string(::getpid()));
  name.append(".");
  name.append(std::to_string(counter.fetch_add(1)));
  return path.parent_path() / name;
}

int RemoveStaleTempFiles(const fs::path& path) {
  std::string prefix(".");  // append(): see TempPathFor
  prefix.append(path.filename().string()).append(".tmp.");
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) return 0;
  int removed = 0;
  for (const fs::directory_entry& e : it) {
    const std::string n = e.path().filename().string();
    if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = LocalWriterPid(std::string_view(n).substr(prefix.size()));
    if (pid < 0 || !ProcessGone(pid)) continue;
    std::error_code rec;
    if (fs::remove(e.path(), rec)) ++removed;
  }
  return removed;
}

void IgnoreFileSizeSignal() {
  ::signal(SIGXFSZ, SIG_IGN);
}

Status WriteFileAtomic(const fs::path& path, std::span<const std::uint8_t> bytes) {
  const std::string_view one(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return WriteFileAtomic(path, std::span<const std::string_view>(&one, 1));
}

Result<AtomicFileWriter> AtomicFileWriter::Open(const fs::path& path) {
  if (path.empty()) return OutputError("output path is empty: give a file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    return OutputError(path.string() + ": is a directory, not a file: give a file name");
  }
  RemoveStaleTempFiles(path);
  AtomicFileWriter w;
  w.path_ = path;
  w.tmp_ = TempPathFor(path);
  w.fd_ = ::open(w.tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (w.fd_ < 0) {
    const int e = errno;
    return OutputError(path.string() + ": cannot create output file (" + ErrnoText(e) + ")" +
                       (WriteAdvice(e).empty() ? ": check that the folder exists and is writable"
                                               : WriteAdvice(e)));
  }
  return w;
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& o) noexcept
    : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), fd_(o.fd_) {
  o.fd_ = -1;
}

AtomicFileWriter::~AtomicFileWriter() {
  Abandon();
}

void AtomicFileWriter::Abandon() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_.c_str());
  fd_ = -1;
}

Status AtomicFileWriter::Append(std::string_view bytes) {
  if (fd_ < 0) return OutputError(path_.string() + ": write after a failed or finished write");
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      Abandon();
      return OutputError(path_.string() + ": write failed (" + ErrnoText(e) + ")" + WriteAdvice(e) +
                         "; the previous file, if any, is unchanged");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status AtomicFileWriter::Commit() {
  if (fd_ < 0) return OutputError(path_.string() + ": write after a failed or finished write");
  const int fd = fd_;
  fd_ = -1;  // from here on this function removes the temporary file itself on failure
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp_.c_str());
    return OutputError(path_.string() + ": flushing the output failed (" + ErrnoText(e) + ")" +
                       WriteAdvice(e) + "; the previous file, if any, is unchanged");
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    return OutputError(path_.string() + ": closing the output failed (" + ErrnoText(e) + ")" +
                       WriteAdvice(e) + "; the previous file, if any, is unchanged");
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    return OutputError(path_.string() + ": cannot move the finished file into place (" +
                       ErrnoText(e) + ")" + WriteAdvice(e));
  }
  SyncFolder(path_.parent_path());
  return Status::Ok();
}

Status WriteFileAtomic(const fs::path& path, std::span<const std::string_view> parts) {
  Result<AtomicFileWriter> w = AtomicFileWriter::Open(path);
  if (!w.ok()) return w.status();
  for (const std::string_view part : parts)
    if (Status s = w->Append(part); !s.ok()) return s;
  return w->Commit();
}

Status WriteFileAtomic(const fs::path& path, std::string_view text) {
  return WriteFileAtomic(
      path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

Result<std::string> ReadFileBytes(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) return InvalidInput(path.string() + ": no such file: check the path");
    return InvalidInput(path.string() + ": cannot open for reading (" + ErrnoText(e) + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat before {};
  if (::fstat(fd, &before) != 0)
    return InvalidInput(path.string() + ": cannot examine the file (" + ErrnoText(errno) + ")");
  if (S_ISDIR(before.st_mode)) return InvalidInput(path.string() + ": is a directory, not a file");
  const bool regular = S_ISREG(before.st_mode);
  std::string data;
  auto read_error = [&](int e) {
    return InvalidInput(path.string() + ": read error after " + std::to_string(data.size()) +
                        " bytes (" + ErrnoText(e) +
                        "): the file or its device is damaged or unavailable");
  };
  if (regular) {
    // Straight into the string (no bounce buffer, one copy): sized from fstat, then one byte
    // more is asked for, so that a file that grew is seen as changed below.
    const auto size = static_cast<std::size_t>(before.st_size);
    data.reserve(size);
    AdviseHugePages(data.data(), size);  // core/huge_pages.h, before resize() first touches it
    data.resize(size);
    std::size_t got = 0;
    while (got < size) {
      const ssize_t n = ::read(fd, data.data() + got, size - got);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int e = errno;
        data.resize(got);
        return read_error(e);
      }
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    data.resize(got);
    char more = 0;
    while (got == size) {
      const ssize_t n = ::read(fd, &more, 1);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return read_error(errno);
      if (n == 1) data.push_back(more);
      break;
    }
  } else {
    std::vector<char> buf(1 << 20);
    while (true) {
      const ssize_t n = ::read(fd, buf.data(), buf.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        return read_error(errno);
      }
      if (n == 0) break;
      data.append(buf.data(), static_cast<std::size_t>(n));
    }
  }
  if (regular) {
    struct stat after {};
    const bool changed = ::fstat(fd, &after) != 0 || after.st_size != before.st_size ||
                         data.size() != static_cast<std::size_t>(before.st_size) ||
                         after.st_mtim.tv_sec != before.st_mtim.tv_sec ||
                         after.st_mtim.tv_nsec != before.st_mtim.tv_nsec;
    if (changed)
      return InvalidInput(path.string() + ": the file changed while it was read (" +
                          std::to_string(before.st_size) + " bytes when opened, " +
                          std::to_string(data.size()) +
                          " read): another program is writing or truncating it; retry when it "
                          "is done");
  }
  return data;
}

}  // namespace st
