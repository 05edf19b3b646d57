#include "core/run_beside.h"

#include <omp.h>

namespace st {

std::future<void> RunBeside(int threads, std::function<void()> fn) {
  return std::async(std::launch::async, [threads, fn = std::move(fn)] {
    omp_set_num_threads(threads < 1 ? 1 : threads);  // this thread's count only
    fn();
  });
}

}  // namespace st
