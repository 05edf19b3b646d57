#include "robustness/limited_run.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string_view>
#include <thread>

#include "support/test_util.h"

#if defined(__SANITIZE_ADDRESS__)
#define ST_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ST_TEST_ASAN 1
#endif
#endif

namespace st::test {

bool UnderAddressSanitizer() {
#ifdef ST_TEST_ASAN
  return true;
#else
  return false;
#endif
}

LimitedRunResult RunLimited(const std::vector<std::string>& args, const LimitedRunOptions& o) {
  namespace fs = std::filesystem;
  // Captured output lives outside the child's working directory, which must stay clean.
  const fs::path io = MakeTempDir("limited");
  const std::string out_path = (io / "out").string(), err_path = (io / "err").string();
  std::vector<std::string> argv_s = {STEREOTOON_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment, with ASan's allocation cap added (built here: the child may only make
  // async-signal-safe calls before exec).
  std::string asan = "ASAN_OPTIONS=";
  if (const char* e = std::getenv("ASAN_OPTIONS")) asan += std::string(e) + ":";
  asan += "max_allocation_size_mb=" + std::to_string(o.address_space_bytes >> 20);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::string_view(*e).rfind("ASAN_OPTIONS=", 0) != 0) envp.push_back(*e);
  if (UnderAddressSanitizer()) envp.push_back(asan.data());
  envp.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) ::_exit(126);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
#ifndef ST_TEST_ASAN
    rlimit lim{o.address_space_bytes, o.address_space_bytes};
    if (::setrlimit(RLIMIT_AS, &lim) != 0) ::_exit(126);
#endif
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  LimitedRunResult r;
  if (pid < 0) return r;
  const auto deadline = std::chrono::steady_clock::now() + o.timeout;
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadAll(out_path);
  r.err = ReadAll(err_path);
  fs::remove_all(io);
  return r;
}

}  // namespace st::test
