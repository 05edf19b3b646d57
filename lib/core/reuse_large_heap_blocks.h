#pragma once
// The process's heap policy for blocks of 32 to 64 MiB (issue 20: page faults of the depth
// objective and the depth stage): such blocks come from the heap and their memory is reused by
// the next one, instead of each being a fresh mapping whose every 4 KiB page is faulted in and
// zeroed by the kernel on first touch.
//
// Who allocates them: OpenCV's semi-global matcher (MODE_HH, lib/depth stereo_matcher.cpp)
// allocates its cost volumes, ≈ 4·W·H·D bytes, on every match and frees them on return: 33.6 MB
// for a full-size match of Spot ×2 (369k triangles) at 1024²: six in that bake's depth
// objective and one more in its depth stage. glibc maps every block above its mmap threshold
// on its own and unmaps it on free; the threshold follows the largest mapped block freed so far
// but stops at 32 MiB (DEFAULT_MMAP_THRESHOLD_MAX), so those volumes were mapped anew every
// time: ≈ 8.2k page faults each (~2.7 µs per 4 KiB page on this VM idle, up to 22 µs under
// load; docs/benchmarks.md "Depth objective, session 13").
//
// What it sets: the mmap threshold to 64 MiB and the trim threshold (the free memory at the top
// of the heap that free() keeps before returning it) to 64 MiB, which is where glibc's dynamic
// rule puts the trim threshold once a 32 MiB block has been freed. Blocks above 64 MiB are still
// mappings of their own. The pipeline returns the heap's free pages (malloc_trim,
// analyze_mesh.cpp) after each keyframe's depth objective and before each keyframe group after
// the first, so that the volumes kept for reuse do not add to a later stage's peak.
//
// Call once at the start of main (the dynamic threshold is then off for the whole process).
// Outputs never depend on it. Returns false when nothing was changed: not glibc, or the user set
// either threshold (GLIBC_TUNABLES=glibc.malloc.mmap_threshold=N or ...trim_threshold=N, or
// MALLOC_MMAP_THRESHOLD_ / MALLOC_TRIM_THRESHOLD_), which is kept.

#include <cstddef>

namespace st {

inline constexpr std::size_t kHeapLargeBlockBytes = std::size_t{64} << 20;

bool ReuseLargeHeapBlocks();

// The heap's free pages back to the system (glibc's malloc_trim(0); elsewhere nothing): the
// one place the pipeline gives back what this policy lets the heap keep (after a keyframe's
// depth objective, before each keyframe group after the first, and inside the objective
// before its acceptance's matches).
void ReturnFreeHeapPages();

}  // namespace st
