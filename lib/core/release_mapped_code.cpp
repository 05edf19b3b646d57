#include "core/release_mapped_code.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace st {

std::size_t ReleaseMappedCode(std::string_view library) {
#if defined(__linux__)
  if (library.empty()) return 0;
  std::FILE* f = std::fopen("/proc/self/maps", "r");
  if (!f) return 0;
  std::size_t advised = 0;
  char line[4096];
  // "start-end perms offset dev inode   path"; only whole lines (a path longer than the
  // buffer is skipped with the rest of its line).
  while (std::fgets(line, sizeof line, f)) {
    const std::size_t len = std::strlen(line);
    if (len == 0 || line[len - 1] != '\n') {
      for (int c = std::fgetc(f); c != EOF && c != '\n'; c = std::fgetc(f)) {
      }
      continue;
    }
    unsigned long start = 0, end = 0;
    char perms[5] = {};
    int path_at = 0;
    if (std::sscanf(line, "%lx-%lx %4s %*s %*s %*s %n", &start, &end, perms, &path_at) < 3)
      continue;
    if (std::strcmp(perms, "r-xp") != 0 || path_at <= 0 || end <= start) continue;
    const std::string_view path(line + path_at, len - 1 - static_cast<std::size_t>(path_at));
    if (path.empty() || path.front() != '/' || path.find(library) == std::string_view::npos)
      continue;
    if (madvise(reinterpret_cast<void*>(start), end - start, MADV_DONTNEED) == 0)
      advised += end - start;
  }
  std::fclose(f);
  return advised;
#else
  (void)library;
  return 0;
#endif
}

}  // namespace st
