#pragma once
// Runs the real `stereotoon` binary as a child process with bounded memory and time (issue 11,
// docs/robustness.md "Bad input"): the child's address space is capped with RLIMIT_AS
// (under AddressSanitizer, which reserves terabytes of shadow address space, the cap is
// ASan's own max_allocation_size_mb instead: any single larger allocation aborts the child),
// and the harness SIGKILLs it after a wall-clock limit. The limit is a hang guard, not a
// speed assertion: healthy runs finish in well under a second.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace st::test {

struct LimitedRunOptions {
  std::filesystem::path cwd;                       // the child's working directory
  std::uint64_t address_space_bytes = 2ull << 30;  // RLIMIT_AS (2 GiB)
  std::chrono::milliseconds timeout{30'000};
};

struct LimitedRunResult {
  int code = -1;           // exit code, or 128 + signal
  bool timed_out = false;  // killed by the harness
  std::string out, err;
};

// True when this test binary (and so, in our builds, the stereotoon binary next to it) is
// built with AddressSanitizer.
bool UnderAddressSanitizer();

LimitedRunResult RunLimited(const std::vector<std::string>& args, const LimitedRunOptions& o);

}  // namespace st::test
