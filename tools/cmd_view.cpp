// `stereotoon view BAKED [--port P] [--host 127.0.0.1] [--web-dir DIR]` (issue 14,
// docs/viewer.md): serves the three.js viewer (web/) and one baked file on a small built-in
// static HTTP server and prints the URL to open; it opens nothing by itself.
//
// The server is deliberately minimal: GET only, one thread per connection, every response
// "Connection: close", files read whole (baked files are tens of MB at most). What it
// serves is fixed at start:
//   /                         web/index.html
//   /<path>                   files under web/ (no dot-files, not web/node_modules)
//   /node_modules/three/build/..., /node_modules/three/examples/jsm/...
//                             the parts of the three package the page imports (and the
//                             Draco decoder in examples/jsm/libs/draco)
//   /baked/<file name>        the baked file given on the command line
// Anything with a "." or ".." segment (also percent-encoded), a backslash or a NUL is
// refused with 403 before any file system access; a mapped path is served only if its
// canonical form stays inside its root (no escape through symlinks). Loopback by default.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "bake/read_baked.h"
#include "gltf/pose_baked_file.h"
#include "cli.h"
#include "core/atomic_file.h"

namespace st::cli {
namespace {

namespace fs = std::filesystem;

struct ViewSettings {
  std::string input;
  int port = 8765;
  std::string host = "127.0.0.1";
  std::string web_dir;  // empty: installed share/stereotoon/web, else the source tree's
};

struct Site {
  fs::path web;             // canonical web/ directory
  fs::path three;           // canonical web/node_modules/three
  fs::path baked;           // canonical baked file
  std::string baked_route;  // "/baked/<file name>" (decoded form)
};

struct Response {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

const char* Reason(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
  }
  return "Error";
}

std::string ContentType(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".wasm") return "application/wasm";
  if (e == ".glb") return "model/gltf-binary";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".md" || e == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decoding of a request path; false on a malformed escape.
bool DecodePath(const std::string& in, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = HexValue(in[i + 1]), lo = HexValue(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out->push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  return true;
}

std::string EncodePathSegment(const std::string& s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  return out;
}

Response Text(int status, const std::string& message) {
  Response r;
  r.status = status;
  r.body = message + "\n";
  return r;
}

// Serves `root / rel` if it is a regular file whose canonical path stays inside `root`.
Response ServeFile(const fs::path& root, const std::string& rel) {
  std::error_code ec;
  const fs::path p = fs::canonical(root / rel, ec);
  if (ec) return Text(404, "not found: /" + rel);
  const std::string ps = p.string(), rs = root.string() + "/";
  if (ps.compare(0, rs.size(), rs) != 0) return Text(403, "refused: outside the served directory");
  if (!fs::is_regular_file(p, ec)) return Text(404, "not found: /" + rel);
  Result<std::string> bytes = ReadFileBytes(p);
  if (!bytes.ok()) return Text(500, "cannot read " + rel);
  Response r;
  r.content_type = ContentType(p);
  r.body = std::move(*bytes);
  return r;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The routing of the header comment. `target` is the request target as sent.
Response Route(const Site& site, const std::string& method, const std::string& target) {
  if (method != "GET") {
    Response r = Text(405, "only GET is served");
    return r;
  }
  std::string raw = target.substr(0, target.find_first_of("?#"));
  std::string path;
  if (raw.empty() || raw[0] != '/' || !DecodePath(raw, &path)) return Text(400, "bad request path");
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos)
    return Text(403, "refused: path with NUL or backslash");
  // Segment check before touching the file system: no ".", "..", or other dot segments.
  std::stringstream segments(path.substr(1));
  std::string seg;
  while (std::getline(segments, seg, '/'))
    if (!seg.empty() && seg[0] == '.') return Text(403, "refused: path traversal or hidden file");
  if (path == "/" || path == "/index.html") return ServeFile(site.web, "index.html");
  if (path == site.baked_route) {
    Result<std::string> bytes = ReadFileBytes(site.baked);
    if (!bytes.ok()) return Text(500, "cannot read the baked file");
    Response r;
    r.content_type = "model/gltf-binary";
    r.body = std::move(*bytes);
    return r;
  }
  if (StartsWith(path, "/node_modules/")) {
    for (const std::string prefix :
         {"/node_modules/three/build/", "/node_modules/three/examples/jsm/"})
      if (StartsWith(path, prefix) && path.size() > prefix.size())
        return ServeFile(site.three, path.substr(std::string("/node_modules/three/").size()));
    return Text(404, "not served: " + path);
  }
  return ServeFile(site.web, path.substr(1));
}

std::string ResponseBytes(const Response& r) {
  std::string h = "HTTP/1.1 " + std::to_string(r.status) + " " + Reason(r.status) + "\r\n";
  h += "Content-Type: " + r.content_type + "\r\n";
  h += "Content-Length: " + std::to_string(r.body.size()) + "\r\n";
  h += "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n";
  if (r.status == 405) h += "Allow: GET\r\n";
  h += "\r\n";
  return h;
}

void SendAll(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // client went away or timed out
    sent += static_cast<std::size_t>(n);
  }
}

struct Server {
  Site site;
  const Io* io = nullptr;
  std::mutex log_mutex;
  std::atomic<int> active{0};

  void Handle(int fd) {
    timeval tv{};
    tv.tv_sec = 10;  // a browser's idle preconnect must not hold a thread forever
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    std::string request;
    char buf[4096];
    constexpr std::size_t kMaxHeader = 16384;
    Response r;
    bool have = false;
    while (request.find("\r\n\r\n") == std::string::npos) {
      if (request.size() > kMaxHeader) {
        r = Text(431, "request header too large");
        have = true;
        break;
      }
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      request.append(buf, static_cast<std::size_t>(n));
    }
    if (!have && request.find("\r\n\r\n") > kMaxHeader && request.size() > kMaxHeader) {
      r = Text(431, "request header too large");
      have = true;
    }
    std::string method, target, version;
    if (!have) {
      if (request.find("\r\n\r\n") == std::string::npos) {
        if (request.empty()) {  // closed or idle connection: nothing to answer
          ::close(fd);
          return;
        }
        r = Text(400, "incomplete request");
      } else {
        std::istringstream line(request.substr(0, request.find("\r\n")));
        line >> method >> target >> version;
        if (method.empty() || target.empty() || !StartsWith(version, "HTTP/1."))
          r = Text(400, "malformed request line");
        else
          r = Route(site, method, target);
      }
    }
    SendAll(fd, ResponseBytes(r) + r.body);
    ::shutdown(fd, SHUT_WR);
    // Read what the client still sends until it closes, so that closing with unread data
    // does not reset the connection before the client has read the answer.
    for (std::size_t drained = 0; drained < (1u << 20);) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      drained += static_cast<std::size_t>(n);
    }
    ::close(fd);
    if (io->verbosity >= 2) {
      std::lock_guard<std::mutex> lock(log_mutex);
      io->Verbose(method + " " + target + " -> " + std::to_string(r.status));
    }
  }
};

// The web directory: --web-dir, else the installed copy beside the binary
// (<prefix>/bin/stereotoon -> <prefix>/share/stereotoon/web), else the source tree's.
Result<fs::path> FindWebDir(const std::string& option) {
  std::vector<fs::path> candidates;
  if (!option.empty()) {
    candidates.push_back(option);
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share/stereotoon/web");
#ifdef STEREOTOON_WEB_SOURCE_DIR
    candidates.push_back(STEREOTOON_WEB_SOURCE_DIR);
#endif
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (!fs::is_regular_file(c / "index.html", ec)) continue;
    if (!fs::is_regular_file(c / "node_modules/three/build/three.module.js", ec))
      return InvalidInput(c.string() +
                          ": three.js is missing (node_modules/three): run scripts/install-npm.sh");
    return fs::canonical(c);
  }
  std::string tried;
  for (const fs::path& c : candidates) tried += " " + c.string();
  return InvalidInput("no viewer directory with index.html found (tried:" + tried +
                      "); pass --web-dir DIR");
}

int RunView(const ViewSettings& s, const Io& io) {
  if (s.port < 0 || s.port > 65535) return io.Fail({Code::kUsage, "--port must be in 0..65535"});
  const std::string host = s.host == "localhost" ? "127.0.0.1" : s.host;
  in_addr addr{};
  if (inet_pton(AF_INET, host.c_str(), &addr) != 1)
    return io.Fail(
        {Code::kUsage, "--host '" + s.host + "': expected an IPv4 address such as 127.0.0.1"});

  Result<fs::path> web = FindWebDir(s.web_dir);
  if (!web.ok()) return io.Fail(web.status());
  Result<std::string> bytes = ReadFileBytes(s.input);
  if (!bytes.ok()) return io.Fail(bytes.status());
  // A file our reader rejects is still served: the page then shows the error itself. Read
  // as `render` reads it (a baked .glb, or an enriched glTF with its animations).
  if (Result<AnimatedBake> a = ReadAnimatedBake(s.input); !a.ok())
    io.Warn(a.status().message() + " (serving it anyway: the viewer will show its error)");

  Server server;
  server.io = &io;
  server.site.web = *web;
  server.site.three = fs::canonical(*web / "node_modules/three");
  server.site.baked = fs::canonical(s.input);
  const std::string name = server.site.baked.filename().string();
  server.site.baked_route = "/baked/" + name;

  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return io.Fail(ProcessingError(std::string("socket: ") + std::strerror(errno)));
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(s.port));
  sa.sin_addr = addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 || ::listen(fd, 64) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return io.Fail(ProcessingError("cannot listen on " + host + ":" + std::to_string(s.port) +
                                   ": " + why +
                                   " (choose another --port, or --port 0 for any free one)"));
  }
  socklen_t len = sizeof sa;
  getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  const int port = ntohs(sa.sin_port);
  if (host.rfind("127.", 0) != 0)
    io.Warn("serving on " + host + ", not loopback: other machines can read " + name);
  // The URL on stdout (one line, flushed: scripts and tests read it); the rest on stderr.
  io.out << "http://" + host + ":" + std::to_string(port) + "/?src=/baked/" +
                EncodePathSegment(name)
         << std::endl;
  io.Info("serving " + s.input + " and the viewer in " + web->string() + "; Ctrl-C stops");

  constexpr int kMaxActive = 64;
  for (;;) {
    const int c = ::accept4(fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) {
      if (errno == EINTR || errno == ECONNABORTED || errno == EMFILE || errno == ENFILE) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      while (server.active.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      return io.Fail(ProcessingError("accept: " + why));
    }
    if (server.active.load() >= kMaxActive) {
      const Response r = Text(503, "busy");
      SendAll(c, ResponseBytes(r) + r.body);
      ::close(c);
      continue;
    }
    ++server.active;
    std::thread([&server, c] {
      server.Handle(c);
      --server.active;
    }).detach();
  }
}

Registrar reg_view(
    "view", "serve the web viewer (three.js) and a baked .glb on 127.0.0.1", 95,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<ViewSettings>();
      sub.add_option("BAKED", s->input, "baked .glb")->required();
      sub.add_option("--port", s->port, "TCP port (0: any free port)")->capture_default_str();
      sub.add_option("--host", s->host, "IPv4 address to listen on")->capture_default_str();
      sub.add_option("--web-dir", s->web_dir,
                     "viewer directory (default: installed share/stereotoon/web, "
                     "else the source tree's web/)");
      AddCommonOptions(sub, common, false);
      return [s](const Io& io) { return RunView(*s, io); };
    });

}  // namespace
}  // namespace st::cli
