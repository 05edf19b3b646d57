#pragma once
// Runs jobs 0..n-1 in child processes (fork), at most `parallel` at once, in index order.
// Each child runs `job(i)` and exits with its code; the text it returns reaches the parent
// through a pipe (read while the child runs, so large results never block it). A child that
// dies of a signal gets code 3 (processing failed) and an empty result. With
// `stop_after_failure`, no job starts after one has failed (running ones finish).
// The parent flushes nothing itself: the caller flushes its streams before calling.
// Used by `bake -j` (lib/pipeline/bake_batch.h): processes, not threads, because every bake
// owns an OpenGL context and the stages are already multithreaded inside.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace st {

struct ChildResult {
  bool started = false;
  int code = 0;
  int signal = 0;  // the signal that killed the child, 0 when it exited
  std::string text;
};

struct ChildJob {
  int code = 0;
  std::string text;
};

std::vector<ChildResult> RunInChildProcesses(std::size_t n, int parallel, bool stop_after_failure,
                                             const std::function<ChildJob(std::size_t)>& job);

}  // namespace st
