#pragma once
// Threading policy for every stage: OpenMP parallel loops with static schedules and no
// floating-point reductions across threads. Each output element is computed by exactly one
// iteration from inputs in a fixed order (gather, not scatter), so results are bit-identical
// for any thread count. `--threads N` sets the count once, through SetThreadCount.
//
// Waiting threads sleep instead of spinning (OMP_WAIT_POLICY=PASSIVE unless the user set
// it), set before the OpenMP runtime starts in every executable that links st_core: the
// default thread count must never make a run slower than one thread on a loaded machine
// (docs/benchmarks.md "Threads under load").

namespace st {

// n <= 0 means DefaultThreadCount(). Affects every later parallel loop in the process (and
// llvmpipe's thread count, LP_NUM_THREADS, unless set).
void SetThreadCount(int n);
int ThreadCount();

// The cores no other process is using: the core count minus the 1-minute load average
// (/proc/loadavg) rounded, at least 1. On a busy machine a second thread only waits at every
// barrier for a partner that the scheduler has parked (measured in docs/benchmarks.md
// "Threads under load"); results do not depend on the count, only the time does.
int DefaultThreadCount();
// The rule itself: procs cores, load runnable processes elsewhere.
int ThreadsForLoad(int procs, double load);

}  // namespace st
