#include "core/run_child_processes.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

namespace st {
namespace {

void WriteAll(int fd, const std::string& s) {
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

struct Running {
  std::size_t index;
  pid_t pid;
  int fd;
};

}  // namespace

std::vector<ChildResult> RunInChildProcesses(std::size_t n, int parallel, bool stop_after_failure,
                                             const std::function<ChildJob(std::size_t)>& job) {
  std::vector<ChildResult> results(n);
  std::vector<Running> running;
  std::size_t next = 0;
  bool stop = false;
  const std::size_t cap = parallel < 1 ? 1 : static_cast<std::size_t>(parallel);
  while ((next < n && !stop) || !running.empty()) {
    while (next < n && !stop && running.size() < cap) {
      const std::size_t i = next++;
      int fds[2];
      if (::pipe(fds) != 0) {
        results[i].code = 3;
        stop = stop || stop_after_failure;
        continue;
      }
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(fds[0]);
        const ChildJob r = job(i);
        WriteAll(fds[1], r.text);
        ::close(fds[1]);
        std::_Exit(r.code);
      }
      ::close(fds[1]);
      if (pid < 0) {
        ::close(fds[0]);
        results[i].code = 3;
        stop = stop || stop_after_failure;
        continue;
      }
      results[i].started = true;
      running.push_back({i, pid, fds[0]});
    }
    if (running.empty()) break;
    std::vector<pollfd> pfds;
    for (const Running& r : running) pfds.push_back({r.fd, POLLIN, 0});
    if (::poll(pfds.data(), pfds.size(), -1) < 0 && errno != EINTR) break;
    for (std::size_t k = running.size(); k-- > 0;) {
      if (!(pfds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Running r = running[k];
      char buf[65536];
      const ssize_t got = ::read(r.fd, buf, sizeof buf);
      if (got > 0) {
        results[r.index].text.append(buf, static_cast<std::size_t>(got));
        continue;
      }
      if (got < 0 && errno == EINTR) continue;
      // End of the pipe: the child is done (or died); collect its status.
      ::close(r.fd);
      int status = 0;
      while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
      ChildResult& res = results[r.index];
      if (WIFEXITED(status)) {
        res.code = WEXITSTATUS(status);
      } else {
        res.code = 3;
        res.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        res.text.clear();
      }
      if (res.code != 0 && stop_after_failure) stop = true;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return results;
}

}  // namespace st
