#include "core/parallel.h"

#include <omp.h>

namespace st {

void SetThreadCount(int n) {
  if (n <= 0) n = omp_get_num_procs();
  omp_set_num_threads(n);
}

int ThreadCount() { return omp_get_max_threads(); }

}  // namespace st
