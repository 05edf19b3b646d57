#pragma once
// Threading policy for every stage: OpenMP parallel loops with static schedules and no
// floating-point reductions across threads. Each output element is computed by exactly one
// iteration from inputs in a fixed order (gather, not scatter), so results are bit-identical
// for any thread count. `--threads N` sets the count once, through SetThreadCount.

namespace st {

// n <= 0 means "all cores". Affects every later parallel loop in the process.
void SetThreadCount(int n);
int ThreadCount();

}  // namespace st
