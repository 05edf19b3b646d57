#pragma once
// Every output file is written through this: bytes go to a temporary file next to the
// destination, are flushed to disk, then renamed over it. A failed or killed run never
// leaves a partial output (rename is atomic within one file system, POSIX).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "core/status.h"

namespace st {

// Writes `bytes` to `path` atomically. On failure returns Code::kOutput naming the path
// and the system error; the destination is untouched and no temporary file is left.
Status WriteFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
Status WriteFileAtomic(const std::filesystem::path& path, std::string_view text);

// Reads a whole file. Code::kInvalidInput when it does not exist or cannot be read.
Result<std::string> ReadFileBytes(const std::filesystem::path& path);

}  // namespace st
