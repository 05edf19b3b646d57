#include "core/parallel.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace st {
namespace {

// libgomp reads OMP_WAIT_POLICY once, in its own constructor, before main runs: a setenv in
// main comes too late (the runtime then spins 300000 iterations at every barrier, and on a
// loaded machine the spinning thread steals the core its partner needs). Functions in
// .preinit_array run before any shared library's constructor, but also before libc has
// installed `environ` (it then points it at the process's original environment array, so a
// setenv there is lost). So the variable is put into that array itself, in place of one
// entry, and the entry is put back by a constructor of the executable, which runs after
// those of the libraries. The entry borrowed is "_=" (the shell's last command, read by
// nobody) when present, else the last one. A value the user set is kept.
char kPassiveWaits[] = "OMP_WAIT_POLICY=PASSIVE";
char** g_borrowed_slot = nullptr;
char* g_borrowed_entry = nullptr;

void PassiveOpenMpWaits(int, char**, char** envp) {
  if (!envp || !envp[0]) return;
  char** slot = nullptr;
  for (char** e = envp; *e; ++e) {
    if (std::strncmp(*e, "OMP_WAIT_POLICY=", 16) == 0) return;
    if (std::strncmp(*e, "_=", 2) == 0 || !e[1]) slot = slot ? slot : e;
  }
  g_borrowed_slot = slot;
  g_borrowed_entry = *slot;
  *slot = kPassiveWaits;
}

__attribute__((constructor)) void GiveBackBorrowedEntry() {
  if (!g_borrowed_slot) return;
  *g_borrowed_slot = g_borrowed_entry;
  g_borrowed_slot = nullptr;
}

}  // namespace

// Only executables have a .preinit_array; st_core is a static library linked into them.
__attribute__((section(".preinit_array"), used)) void (*const kPassiveOpenMpWaits)(
    int, char**, char**) = &PassiveOpenMpWaits;

int DefaultThreadCount() {
  const int procs = omp_get_num_procs();
  double load = 0;
  int others_now = -1;  // runnable threads elsewhere right now; -1 unread
  // /proc/loadavg: "1-min 5-min 15-min running/total last-pid". `running` counts this thread
  // too. Three reads 1 ms apart, the smallest count kept: a thread that runs only for an
  // instant is not taken for a busy core, one that computes is runnable in every read.
  for (int i = 0; i < 3; ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (!f) break;
    double l1 = 0;
    int running = 0;
    if (std::fscanf(f, "%lf %*f %*f %d/", &l1, &running) == 2) {
      load = l1;
      others_now = others_now < 0 ? running - 1 : std::min(others_now, running - 1);
    }
    std::fclose(f);
  }
  return ThreadsForLoad(procs, std::max(load, static_cast<double>(others_now)));
}

int ThreadsForLoad(int procs, double load) {
  if (!(load >= 0)) load = 0;
  const int busy = static_cast<int>(load + 0.5);
  return busy >= procs ? 1 : procs - busy;
}

void SetThreadCount(int n) {
  if (n <= 0) n = DefaultThreadCount();
  omp_set_num_threads(n);
  // llvmpipe's rasterizer threads (read when the first GL context is created), unless the
  // user chose: as many as ours, so a loaded machine is not oversubscribed by them either.
  setenv("LP_NUM_THREADS", std::to_string(n).c_str(), 0);
}

int ThreadCount() { return omp_get_max_threads(); }

}  // namespace st
