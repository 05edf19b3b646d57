#include "core/limit_malloc_arenas.h"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace st {

bool LimitMallocArenas() {
#if defined(__GLIBC__)
  // The user's own choice (GLIBC_TUNABLES=glibc.malloc.arena_max=N) is kept.
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.arena_max")) return false;
  return mallopt(M_ARENA_MAX, 1) == 1;
#else
  return false;
#endif
}

}  // namespace st
