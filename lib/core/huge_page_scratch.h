#pragma once
// Scratch arrays on transparent huge pages whose advice is withdrawn when they are freed
// (issue 20: the curvature stage's ~6-8k first-touch page faults on Spot ×2, most of them the
// 4 KiB heads and tails of arrays advised after malloc, core/huge_pages.h).
//
// What it is: the regions of one pass's scratch, packed in order (each 64-byte aligned) into as
// few malloc blocks as fit below kHeapLargeBlockBytes (core/reuse_large_heap_blocks.h: so that
// they come from the heap, and their memory is reused by later stages after the free). Each
// block starts on a 2 MiB boundary (posix_memalign) and is rounded up to whole huge pages, all
// advised MADV_HUGEPAGE before anything is written: first touching a block takes one fault per
// 2 MiB instead of one per 4 KiB. At most one huge page per block beyond the request, and only
// while it lives.
//
// Why it withdraws the advice: freed blocks stay in the heap and are reused by later stages;
// once the pipeline returns the heap's free pages (ReturnFreeHeapPages), a later write into a
// still-advised region makes a whole 2 MiB page resident again (session 13: aligned, wholly
// advised scratch blocks raised the budget bake's peak RSS by 15-20 MB). So the destructor
// advises MADV_NOHUGEPAGE over each block before std::free (the huge pages already resident stay
// as they are, and are reused without faults until their memory is given back; with the VM's
// transparent_hugepage mode "madvise", NOHUGEPAGE is what unadvised heap memory does anyway).
// `keep_inside` then gives the advice back over the whole huge pages inside each region of at
// least that size: what advising each array after malloc (AdviseHugePages) used to leave in the
// heap. Withdrawing all of it cost the 4-keyframe budget bake ≈ 23k more page faults on average
// (9 runs against 12 of main), keeping that part ≈ 11k (6 runs; within that bake's run-to-run
// spread of ±25k), while the 1-keyframe bake makes ≈ 6k fewer (docs/benchmarks.md "Curvature
// stage, session 14").
//
// Only advice: where the kernel declines (transparent_hugepage "never", no free huge page) the
// pages are 4 KiB ones. The bytes are uninitialised, as from malloc. Outputs never depend on it.

#include <cstddef>
#include <initializer_list>
#include <vector>

namespace st {

class HugePageScratch {
 public:
  // One region per entry of `bytes` (a size may be 0), in that order. `keep_inside`: on free,
  // regions of at least that many bytes keep the advice over the whole huge pages inside them
  // (what AdviseHugePages on each region alone would have left); the rest is withdrawn.
  explicit HugePageScratch(std::initializer_list<std::size_t> bytes,
                           std::size_t keep_inside = ~std::size_t{0});
  ~HugePageScratch();
  HugePageScratch(const HugePageScratch&) = delete;
  HugePageScratch& operator=(const HugePageScratch&) = delete;

  // Region i: bytes[i] bytes, 64-byte aligned, uninitialised.
  void* region(std::size_t i) const { return regions_[i]; }
  template <class T>
  T* region_as(std::size_t i) const {
    return static_cast<T*>(regions_[i]);
  }
  // The malloc blocks (for tests): each 2 MiB aligned, a whole number of huge pages.
  struct Block {
    void* p;
    std::size_t bytes;
  };
  const std::vector<Block>& blocks() const { return blocks_; }

 private:
  std::vector<void*> regions_;
  std::vector<std::size_t> bytes_;
  std::vector<Block> blocks_;
  std::size_t keep_inside_;
};

}  // namespace st
