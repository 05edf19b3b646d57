#pragma once
// Large blocks on transparent huge pages while a scope is open (issue 20: first-touch page
// faults of the mesh stage). While any LargeBlocksOnHugePages object lives, every
// `operator new` of at least kLargeBlockBytes (1 MiB: std::vector, std::string and
// std::unique_ptr<T[]> storage, i.e. a reader's file bytes and arrays, the mesh arrays, the
// checks' and the weld's scratch) is a malloc block whose start is 2 MiB aligned
// (posix_memalign) and whose whole 2 MiB pages are advised as transparent huge pages
// (MADV_HUGEPAGE, core/huge_pages.h) before anything is written to it, so that first touching
// it takes one page fault per 2 MiB instead of one per 4 KiB. It is an ordinary malloc block
// otherwise: delete frees it, and malloc reuses its memory later (advised pages stay advised).
//
// Why: on the 2-core VM of docs/benchmarks.md a first-touched 4 KiB page costs ~2.7 µs idle
// and up to 22 µs under load; a first-touched huge page 0.24 µs per 4 KiB (64 MB, best of 7,
// load 7). malloc hands out a large block 16 bytes past a 4 KiB-aligned start, so advice given
// after malloc (AdviseHugePages) covers only the whole huge pages inside the block: a 4.4 MB
// array gets one or two and the rest faults 4 KiB at a time, a 1.5 MB one none. glibc's own
// switch (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) can only be set before the process starts,
// and for all of it.
//
// Why a scope and not the whole process: the mesh stage allocates its large blocks once per
// mesh, where first touch is the cost; the later stages reuse heap memory between keyframes.
// A first version that gave every large block of the process a mapping of its own (unmapped
// on delete) raised the budget bake's page faults 68.3k -> 96.1k and its peak RSS by 13 MB.
//
// Memory: a block's tail beyond its last whole huge page is a huge page too when it is at
// least half of one, 4 KiB pages otherwise (so a block of 1 to 2 MiB is one huge page): at
// most 1 MiB beyond the request, resident only once touched. Only advice: where the kernel
// declines (transparent_hugepage "never", no free huge page) the pages are 4 KiB ones.
// Outputs never depend on it.
//
// The replaced `operator new(std::size_t)` is in large_blocks_on_huge_pages.cpp (libstdc++'s
// array and nothrow forms call it; its operator delete is std::free); with no scope open it is
// malloc. It is left out of sanitizer builds, whose runtimes must see every allocation. Scopes
// may nest and may be opened on any thread; a block that any thread asks for while one is open
// is a large block.

#include <cstddef>

namespace st {

//
// Scratch scopes (session 12): a scope opened with kVertexArrayBytes as `smallest` also
// makes every block of 512 KiB to 1 MiB a large block, and rounds every large block up to
// whole huge pages, tail included. That is for code whose blocks all die with the scope
// (ComputeMeshStats' union-finds, corner offsets and used flags, 738 KB each at 184k
// vertices, the OBJ reader's later chunks, the file's bytes: most of a fresh LoadMesh's
// ~1340 page faults of 4 KiB, ~2.7 µs each idle): one 2 MiB fault instead of up to 256 small
// ones, at the price of up to 1.5 MiB more per block while it lives. The same process-wide reach as
// the large blocks: while such a scope is open, every thread's blocks of that size are huge-page
// blocks too (in a bake, the G-buffer warm-up thread's beside the load stage; its blocks of that
// size are few). Blocks that outlive the scope (the mesh's own arrays, a LoadedMesh's maps) are
// allocated outside such scopes, so the resident size after the mesh stage is unchanged.
// Session 13: the mesh stage opens none any more. Its scratch blocks (2 MiB aligned, whole
// huge pages, made between the mesh's own arrays) left glibc's heap in pieces that the next
// load's blocks did not fit: a process loading spot-loop2 again and again grew its heap by
// ~12 MB a load for about ten loads (61 -> 250 MB resident), each load first-touching fresh
// memory (the kernel's page clearing 42% of the CPU samples; the OBJ inspect row 313 -> 250
// MB/s). A scope run once per process does not meet that; one run per mesh of a batch may.

inline constexpr std::size_t kLargeBlockBytes = std::size_t{1} << 20;
inline constexpr std::size_t kVertexArrayBytes = std::size_t{1} << 19;

class LargeBlocksOnHugePages {
 public:
  // `smallest`: kLargeBlockBytes, or kVertexArrayBytes for scratch-only code (above).
  explicit LargeBlocksOnHugePages(std::size_t smallest = kLargeBlockBytes);
  ~LargeBlocksOnHugePages();
  LargeBlocksOnHugePages(const LargeBlocksOnHugePages&) = delete;
  LargeBlocksOnHugePages& operator=(const LargeBlocksOnHugePages&) = delete;
  // False in sanitizer builds and off Linux, where a scope changes nothing.
  static bool Available();

 private:
  bool vertex_arrays_ = false;
};

}  // namespace st
