#include "core/atomic_file.h"

#include <fcntl.h>
#include <omp.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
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

namespace {

// The checks and messages both readers below share.
struct OpenedFile {
  int fd = -1;
  struct stat before {};
  ~OpenedFile() {
    if (fd >= 0) ::close(fd);
  }
  bool regular() const { return S_ISREG(before.st_mode); }
};

Status OpenForReading(const fs::path& path, OpenedFile& f) {
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) {
    const int e = errno;
    if (e == ENOENT) return InvalidInput(path.string() + ": no such file: check the path");
    return InvalidInput(path.string() + ": cannot open for reading (" + ErrnoText(e) + ")");
  }
  if (::fstat(f.fd, &f.before) != 0)
    return InvalidInput(path.string() + ": cannot examine the file (" + ErrnoText(errno) + ")");
  if (S_ISDIR(f.before.st_mode))
    return InvalidInput(path.string() + ": is a directory, not a file");
  return Status::Ok();
}

Status ReadError(const fs::path& path, std::size_t got, int e) {
  return InvalidInput(path.string() + ": read error after " + std::to_string(got) + " bytes (" +
                      ErrnoText(e) + "): the file or its device is damaged or unavailable");
}

// A regular file read whole: `got` bytes, counting the one asked for beyond its size at open.
Status UnchangedSince(const fs::path& path, const OpenedFile& f, std::size_t got) {
  struct stat after {};
  const bool changed = ::fstat(f.fd, &after) != 0 || after.st_size != f.before.st_size ||
                       got != static_cast<std::size_t>(f.before.st_size) ||
                       after.st_mtim.tv_sec != f.before.st_mtim.tv_sec ||
                       after.st_mtim.tv_nsec != f.before.st_mtim.tv_nsec;
  if (changed)
    return InvalidInput(path.string() + ": the file changed while it was read (" +
                        std::to_string(f.before.st_size) + " bytes when opened, " +
                        std::to_string(got) +
                        " read): another program is writing or truncating it; retry when it "
                        "is done");
  return Status::Ok();
}

// A pipe or FIFO, to its end.
Status ReadStream(const fs::path& path, const OpenedFile& f, std::string& data) {
  std::vector<char> buf(1 << 20);
  while (true) {
    const ssize_t n = ::read(f.fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return ReadError(path, data.size(), errno);
    }
    if (n == 0) return Status::Ok();
    data.append(buf.data(), static_cast<std::size_t>(n));
  }
}

// [offset, offset + n) of the file into p: *got bytes (fewer at the file's end); 0, or the
// errno of a failed read after *got bytes.
int ReadAt(int fd, char* p, std::size_t n, std::size_t offset, std::size_t* got) {
  *got = 0;
  while (*got < n) {
    const ssize_t r = ::pread(fd, p + *got, n - *got, static_cast<off_t>(offset + *got));
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (r == 0) break;
    *got += static_cast<std::size_t>(r);
  }
  return 0;
}

}  // namespace

Result<std::string> ReadFileBytes(const fs::path& path) {
  OpenedFile f;
  if (Status s = OpenForReading(path, f); !s.ok()) return s;
  std::string data;
  if (!f.regular()) {
    if (Status s = ReadStream(path, f, data); !s.ok()) return s;
    return data;
  }
  // Straight into the string (no bounce buffer, one copy): sized from fstat, then one byte
  // more is asked for, so that a file that grew is seen as changed below.
  const auto size = static_cast<std::size_t>(f.before.st_size);
  data.reserve(size);
  AdviseHugePages(data.data(), size);  // core/huge_pages.h, before resize() first touches it
  data.resize(size);
  std::size_t got = 0;
  if (const int e = ReadAt(f.fd, data.data(), size, 0, &got); e) return ReadError(path, got, e);
  data.resize(got);
  if (got == size) {
    char more = 0;
    std::size_t n = 0;
    if (const int e = ReadAt(f.fd, &more, 1, size, &n); e) return ReadError(path, size, e);
    if (n == 1) data.push_back(more);
  }
  if (Status s = UnchangedSince(path, f, data.size()); !s.ok()) return s;
  return data;
}

Result<FileBytes> ReadFileInParallel(const fs::path& path) {
  OpenedFile f;
  if (Status s = OpenForReading(path, f); !s.ok()) return s;
  FileBytes out;
  if (!f.regular()) {
    std::string data;
    if (Status s = ReadStream(path, f, data); !s.ok()) return s;
    out.size = data.size();
    out.data.reset(new char[std::max<std::size_t>(out.size, 1)]);
    std::memcpy(out.data.get(), data.data(), out.size);
    return out;
  }
  const auto size = static_cast<std::size_t>(f.before.st_size);
  out.data.reset(new char[std::max<std::size_t>(size, 1)]);  // not zeroed
  AdviseHugePages(out.data.get(), size);  // (done already when a LargeBlocksOnHugePages is open)
  // Blocks start on whole huge pages of the buffer, so no two threads fault the same one.
  const auto base = reinterpret_cast<std::uintptr_t>(out.data.get());
  const int threads = static_cast<int>(
      std::clamp<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(omp_get_max_threads()),
                                                    size / kParallelReadBlockBytes),
                              1, 64));
  std::vector<std::size_t> cut(static_cast<std::size_t>(threads) + 1, size);
  cut[0] = 0;
  for (int k = 1; k < threads; ++k) {
    const std::uintptr_t at = (base + size * k / threads) & ~(kHugePageBytes - 1);
    cut[k] = std::max(cut[k - 1], static_cast<std::size_t>(at > base ? at - base : 0));
  }
  std::vector<std::size_t> got(static_cast<std::size_t>(threads), 0);
  std::vector<int> error(static_cast<std::size_t>(threads), 0);
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (threads > 1)
  for (int k = 0; k < threads; ++k)
    error[k] = ReadAt(f.fd, out.data.get() + cut[k], cut[k + 1] - cut[k], cut[k], &got[k]);
  // In file order, as one read would meet them: an error, else the bytes up to a short block.
  std::size_t total = 0;
  for (int k = 0; k < threads; ++k) {
    total = cut[k] + got[k];
    if (error[k]) return ReadError(path, total, error[k]);
    if (total < cut[k + 1]) break;
  }
  if (total == size) {
    char more = 0;
    std::size_t n = 0;
    if (const int e = ReadAt(f.fd, &more, 1, size, &n); e) return ReadError(path, size, e);
    total += n;
  }
  if (Status s = UnchangedSince(path, f, total); !s.ok()) return s;
  out.size = size;
  return out;
}

}  // namespace st
