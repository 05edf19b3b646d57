#pragma once
// Peak memory (issue 20): a shared library's code pages that the process will not execute for
// a while leave its resident set. The pipeline's case is llvmpipe's compiler, libLLVM: its
// code is run while Mesa compiles the G-buffer program and its variants (the first renders),
// and then ≈ 47 MB of it stays resident (`/proc/self/smaps`, Spot ×2 at 1024²) through the
// light, depth-objective and matcher stages, which run no GL at all.
//
// ReleaseMappedCode drops the resident pages of every mapping of the process that is
// executable and not writable (`r-xp` in /proc/self/maps) and whose path contains `library`,
// with madvise(MADV_DONTNEED). Such pages are clean copies of the file, so nothing is lost:
// if the code runs again (a later render that compiles), the kernel maps them back from the
// page cache (a minor fault per 4 KiB page). Read-only data mappings (`r--p`, which hold
// relocated tables) and writable ones are never touched. Pages that other processes map stay
// in the page cache; only this process's resident set shrinks (what `ru_maxrss` counts).
//
// Returns the bytes of the mappings advised (0 when none matched or /proc is unreadable);
// outputs never depend on it. Linux only (a no-op returning 0 elsewhere).

#include <cstddef>
#include <string_view>

namespace st {
std::size_t ReleaseMappedCode(std::string_view library);
}  // namespace st
