#pragma once
// Stage overlap (issue 20): work that runs on a thread of its own beside a serial step of the
// caller (the bake's report-only matcher measures beside the Draco encode, bake_batch.cpp).

#include <functional>
#include <future>

namespace st {

// Runs `fn` on a new thread whose parallel loops use `threads` (>= 1; values below are taken
// as 1) threads of their own: a new thread would otherwise start with OpenMP's default count,
// not ThreadCount() (core/parallel.h). Nothing else of the process changes. The future's
// destructor waits for `fn`, also on an early return or an exception; get() rethrows what
// `fn` threw. The caller keeps everything `fn` refers to alive until then, and `fn` must not
// write what the caller reads meanwhile.
std::future<void> RunBeside(int threads, std::function<void()> fn);

}  // namespace st
