// One malloc arena for the process (lib/core/limit_malloc_arenas.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/limit_malloc_arenas.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace st {
namespace {

#if defined(__GLIBC__)
// glibc's arenas in use: malloc_info writes one <heap nr="..."> element per arena.
int ArenaCount() {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&text, &size);
  if (!f) return -1;
  malloc_info(0, f);
  std::fclose(f);
  const std::string xml(text, size);
  std::free(text);
  int n = 0;
  for (std::size_t at = xml.find("<heap nr="); at != std::string::npos;
       at = xml.find("<heap nr=", at + 1))
    ++n;
  return n;
}

// A new thread that allocates: glibc gives it an arena of its own unless limited.
void AllocateOnANewThread() {
  std::thread t([] {
    void* volatile p = std::malloc(4096);
    std::free(p);
  });
  t.join();
}

TEST(LimitMallocArenas, NewThreadsShareTheOneArena) {
  unsetenv("GLIBC_TUNABLES");  // (read at start-up; only our own check looks at it here)
  ASSERT_TRUE(LimitMallocArenas());
  const int before = ArenaCount();
  ASSERT_GE(before, 1);
  for (int i = 0; i < 3; ++i) AllocateOnANewThread();
  EXPECT_EQ(ArenaCount(), before);
}

TEST(LimitMallocArenas, KeepsTheUsersOwnChoice) {
  setenv("GLIBC_TUNABLES", "glibc.malloc.arena_max=4", 1);
  EXPECT_FALSE(LimitMallocArenas());
  unsetenv("GLIBC_TUNABLES");
}
#endif

}  // namespace
}  // namespace st
