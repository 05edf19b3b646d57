#pragma once
// The process's heap policy (peak memory, issue 20): one glibc malloc arena for all threads.
//
// glibc gives each thread that meets a locked arena a new one (up to 8 per core), and every
// arena keeps the blocks freed into it for its own threads. The pipeline's parallel stages
// (OpenMP workers, llvmpipe's rasterizer threads) free image-sized scratch blocks (1–16 MB at
// 1024²) into their arenas, where the main thread's next records cannot reuse them: the peak
// RSS of a bake then depends on which thread happened to allocate what (measured on Spot ×2,
// 369k triangles, 1024², 2 keyframes, `--threads 2`: 397 or 429 MB from run to run with the
// default, 400 MB every run with one arena; docs/benchmarks.md "Memory (session 9)").
// Hot loops allocate nothing (brief), so the one arena's lock is not contended; measured CPU
// time is the same or lower (fewer arenas to fault in).
//
// Call once at the start of main, before any thread is started (an arena a thread already
// has stays in use). Outputs do not depend on it. Returns false when nothing was changed: not
// glibc, or the user chose the arena count (GLIBC_TUNABLES=glibc.malloc.arena_max=N).

namespace st {

bool LimitMallocArenas();

}  // namespace st
