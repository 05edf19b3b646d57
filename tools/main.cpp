// stereotoon: the one executable. All logic is in the st_cli object library (tools/cli.h),
// which the tests link too.
#include <cstdlib>
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
  // Build farms run many stereotoon processes at once: OpenMP threads that spin at barriers
  // then steal each other's cores (measured: `lines` 1.5 s → 12–20 s on a loaded 2-core
  // machine). Passive waiting unless the user chose otherwise; set before the runtime starts.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  return st::cli::Main(argc, argv, std::cout, std::cerr);
}
