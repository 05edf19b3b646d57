#pragma once
// Threading policy for every stage: OpenMP parallel loops, with static or dynamic schedules,
// and no floating-point reductions across threads. `--threads N` sets the count once, through
// SetThreadCount.
//
// Determinism (results bit-identical for any thread count, and from run to run) rests on the
// loop bodies, not on the schedule: each output element (or fixed block of elements) is
// computed by exactly one iteration, from inputs in a fixed order (gather, not scatter), and no
// value is carried from one iteration to the next. The schedule then decides only which thread
// runs an iteration and when, which no output can see. So:
// - static (`schedule(static)`, the default): contiguous blocks, one per thread; for uniform
//   work. Loops that split a range by omp_get_thread_num() / omp_get_num_threads() themselves
//   (the readers' first-error search, the weld's hash partitions, the harmonic solver's
//   lagged rows) combine per-thread results exactly (integer counts, min/max, union-find
//   links) or in block order, so the split does not show either.
// - dynamic (`schedule(dynamic, chunk)`): iterations handed to whichever thread is free; for
//   uneven work — curvature's per-vertex and per-face passes (one-rings of different sizes),
//   the stereo matcher's batches (stereo_matcher.h MatchStereoBatch, match_toon_stereo.h: one
//   serial OpenCV match per iteration, crops of different sizes), the depth objective's poll
//   points and the offsets' independent solves. The same values as static, since an iteration
//   writes only its own outputs; what it must not do is accumulate into per-thread state whose
//   value depends on which iterations that thread got (scratch that an iteration overwrites
//   before reading, like the objective's per-thread harmonic workspaces, is fine).
// - reductions: OpenMP `reduction` clauses only over exact operations (integer +, min, max,
//   &&), whose result does not depend on the grouping; floating-point sums are made per fixed
//   chunk (independent of the thread count, e.g. ToonEvaluator's chunks) and the chunks
//   combined in order by one thread.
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

// The cores no other process is using: the core count minus the busy cores elsewhere, at
// least 1. Busy cores: the larger of the 1-minute load average and the threads runnable
// elsewhere right now (the running count of /proc/loadavg less this thread, the smallest of
// three reads 1 ms apart), rounded. The load average alone lags: it follows the runnable count
// with a 1-minute time constant, updated every 5 s, so two busy processes started 2 s before
// have raised it by 0.16 at most, and on a machine idle until then a run started beside them
// took both cores and shared each with a busy loop (the Bake budget's threads-under-load row). On a
// busy machine a second thread only waits at every barrier for a partner that the scheduler has
// parked (measured in docs/benchmarks.md "Threads under load"); results do not depend on the count,
// only the time does.
int DefaultThreadCount();
// The rule itself: procs cores, load runnable processes elsewhere.
int ThreadsForLoad(int procs, double load);

}  // namespace st
