// stereotoon: the one executable. All logic is in the st_cli object library (tools/cli.h),
// which the tests link too.
#include <iostream>

#include "cli.h"
#include "core/limit_malloc_arenas.h"
#include "core/reuse_large_heap_blocks.h"

int main(int argc, char** argv) {
  // Build farms run many stereotoon processes at once: OpenMP threads that spin at barriers
  // then steal each other's cores (measured: `lines` 1.5 s → 12–20 s on a loaded 2-core
  // machine). Waits are passive unless the user chose otherwise: lib/core/parallel.cpp sets
  // that before the OpenMP runtime starts (here in main would be too late).
  // One malloc arena for all threads, before any thread starts (peak memory, issue 20:
  // lib/core/limit_malloc_arenas.h).
  st::LimitMallocArenas();
  // Blocks of 32 to 64 MiB (the stereo matcher's cost volumes) reuse heap memory instead of
  // being faulted in anew for every match (lib/core/reuse_large_heap_blocks.h).
  st::ReuseLargeHeapBlocks();
  return st::cli::Main(argc, argv, std::cout, std::cerr);
}
