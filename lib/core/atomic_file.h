#pragma once
// Every output file is written through this (docs/robustness.md "Writing files"): bytes go to
// a temporary file `.<name>.tmp.<host>.<pid>.<n>` next to the destination, are flushed to
// disk, then renamed over it, and the folder is flushed. A failed, killed or concurrent run
// never leaves a partial or mixed output: rename(2) is atomic within one file system (POSIX;
// NFS and other network file systems give the same guarantee for a rename within one
// folder), so every reader sees the complete previous file or the complete new one.
//
// A run that is killed leaves its temporary file behind. The next write of the same
// destination removes the temporary files of that destination whose writer is gone: same
// host (the name's host part equals ours; names without one, from older versions, count as
// ours) and the process id no longer exists (or is a zombie). Files of live processes and of
// other hosts are never touched.
//
// Writes fail with an error instead of killing the process when the file-size limit is
// reached (RLIMIT_FSIZE, as a full quota looks to many programs) once IgnoreFileSizeSignal()
// has run (the CLI calls it first thing): write(2) then returns EFBIG.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/status.h"

namespace st {

// Writes `bytes` to `path` atomically. On failure returns Code::kOutput naming the path, the
// system error and what to do; the destination is untouched and no temporary file is left.
Status WriteFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
Status WriteFileAtomic(const std::filesystem::path& path, std::string_view text);
// The concatenation of `parts`, written one after the other (no joined copy in memory).
Status WriteFileAtomic(const std::filesystem::path& path, std::span<const std::string_view> parts);

// The same, streamed: Open creates the temporary file (the errors of WriteFileAtomic's
// start), Append writes bytes after the previous ones, Commit flushes, renames over `path`
// and flushes the folder. A writer destroyed (or failed) before a successful Commit removes
// its temporary file: the destination is untouched. Appends must not run concurrently; a
// producer may format the next part while the previous one is appended (the curvature CSV:
// an OpenMP ordered loop). WriteFileAtomic is Open, Append of each part, Commit.
class AtomicFileWriter {
 public:
  static Result<AtomicFileWriter> Open(const std::filesystem::path& path);
  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&&) = delete;
  ~AtomicFileWriter();

  Status Append(std::string_view bytes);
  Status Commit();

 private:
  AtomicFileWriter() = default;
  void Abandon();  // closes and removes the temporary file, if still open
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
};

// The temporary name WriteFileAtomic uses for `path` (exposed for tests and docs).
std::filesystem::path TempPathFor(const std::filesystem::path& path);

// Removes `.<name>.tmp.*` files next to `path` left by dead processes of this host (above).
// Returns how many were removed. WriteFileAtomic calls it.
int RemoveStaleTempFiles(const std::filesystem::path& path);

// SIGXFSZ → ignored, so that exceeding the file-size limit is an error (EFBIG), not death.
void IgnoreFileSizeSignal();

// Reads a whole file: regular files, and also pipes and FIFOs (read to the end). Errors are
// Code::kInvalidInput naming the path and the reason: missing, a folder, unreadable, a read
// error (with the system's reason), or a regular file that changed size while it was read
// (another program is writing or truncating it: retry when it is done).
Result<std::string> ReadFileBytes(const std::filesystem::path& path);

// A file's bytes in a buffer of their own (ReadFileInParallel).
struct FileBytes {
  std::unique_ptr<char[]> data;  // at least one byte, even for an empty file
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};
// ReadFileBytes' contract and messages (and the same bytes), for the mesh readers' large
// inputs (issue 20): the buffer is not zero-filled before the read (std::string's resize
// writes every byte once more than the read does), and a regular file of at least two
// kParallelReadBlockBytes is read by up to omp_get_max_threads() threads at once, each
// pread(2)-ing one block of the file (blocks start on the buffer's 2 MiB pages, so each
// thread also takes the first-touch faults and the kernel's zeroing of its own pages). A read
// error is reported in the first block that failed (after the bytes before it in the file), a
// short block (the file shrank) as a changed file. Pipes and FIFOs are read to their end by the
// calling thread. Call it outside parallel regions (nested regions get one thread: a serial read).
inline constexpr std::size_t kParallelReadBlockBytes = std::size_t{1} << 21;
Result<FileBytes> ReadFileInParallel(const std::filesystem::path& path);

}  // namespace st
