// The web viewer's C++ side (issue 14, docs/viewer.md): `stereotoon view`'s static server
// (started as a subprocess on an ephemeral port, spoken to over a real socket), and the JS
// port of the keyframe interpolation and of the off-axis rig (web/src/frame_state.js,
// web/src/stereo.js) against lib/render/frame_state and lib/view/camera, through node.
// The browser itself is tested by tests/web/browser_test.mjs (CTest web_browser).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "../bake/bake_test_util.h"
#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "core/atomic_file.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = STEREOTOON_SOURCE_DIR;

bool InCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// The page's three.js comes from web/node_modules (scripts/install-npm.sh). Required in CI.
#define REQUIRE_WEB_NPM()                                                                 \
  do {                                                                                    \
    if (!fs::exists(kSource / "web/node_modules/three/build/three.module.js")) {          \
      if (InCi()) FAIL() << "web/node_modules missing: scripts/install-npm.sh (CI=true)"; \
      GTEST_SKIP() << "web/node_modules missing: run scripts/install-npm.sh";             \
    }                                                                                     \
  } while (0)

fs::path WriteAsset(const fs::path& dir, const std::string& name, bool draco) {
  BakedAsset a = test::MakeAsset(test::Icosphere(1.0, 2), 2);
  BakeWriteOptions o;
  o.draco = draco;
  Result<std::vector<std::uint8_t>> bytes = EncodeGlb(a, o);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes->data()),
             static_cast<std::streamsize>(bytes->size()));
  return p;
}

// `stereotoon view ...` as a child process; the first stdout line is the URL.
class ViewProcess {
 public:
  explicit ViewProcess(const std::vector<std::string>& args) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      close(out[0]);
      close(out[1]);
      std::vector<std::string> all = {STEREOTOON_BINARY, "view"};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& s : all) argv.push_back(s.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    // Read the first line (20 s at most).
    std::string line;
    pollfd p{out[0], POLLIN, 0};
    while (line.find('\n') == std::string::npos && poll(&p, 1, 20000) > 0) {
      char c[256];
      const ssize_t n = read(out[0], c, sizeof c);
      if (n <= 0) break;
      line.append(c, static_cast<std::size_t>(n));
    }
    close(out[0]);
    url_ = line.substr(0, line.find('\n'));
    std::smatch m;
    if (std::regex_search(url_, m, std::regex(R"(^http://127\.0\.0\.1:(\d+)(/\S*)$)"))) {
      port_ = std::stoi(m[1]);
      path_ = m[2];
    }
  }
  ~ViewProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  int port() const { return port_; }
  const std::string& url() const { return url_; }
  const std::string& path() const { return path_; }  // "/?src=/baked/..."

 private:
  pid_t pid_ = -1;
  int port_ = -1;
  std::string url_, path_;
};

struct HttpReply {
  int status = -1;
  std::string headers;
  std::string body;
};

// Sends `request` verbatim to 127.0.0.1:port and reads until the server closes.
HttpReply Raw(int port, const std::string& request) {
  HttpReply r;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    close(fd);
    return r;
  }
  send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string all;
  char buf[65536];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    all.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  const std::size_t end = all.find("\r\n\r\n");
  if (end == std::string::npos) return r;
  r.headers = all.substr(0, end);
  r.body = all.substr(end + 4);
  std::sscanf(r.headers.c_str(), "HTTP/1.1 %d", &r.status);
  return r;
}

HttpReply Get(int port, const std::string& target) {
  return Raw(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
}

TEST(ViewServer, ServesThePageThreeJsAndTheBakedFile) {
  REQUIRE_WEB_NPM();
  const fs::path dir = test::MakeTempDir("view");
  const fs::path glb = WriteAsset(dir, "asset one.glb", true);
  ViewProcess view({glb.string(), "--port", "0"});
  ASSERT_GT(view.port(), 0) << "no URL printed: '" << view.url() << "'";
  EXPECT_EQ(view.path(), "/?src=/baked/asset%20one.glb");

  const HttpReply page = Get(view.port(), "/?src=/baked/asset%20one.glb");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.headers.find("Content-Type: text/html"), std::string::npos);
  EXPECT_NE(page.body.find("<title>stereotoon viewer</title>"), std::string::npos);
  EXPECT_EQ(page.body, test::ReadAll(kSource / "web/index.html"));

  const HttpReply js = Get(view.port(), "/src/main.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.headers.find("Content-Type: text/javascript"), std::string::npos);
  EXPECT_EQ(js.body, test::ReadAll(kSource / "web/src/main.js"));

  const HttpReply file = Get(view.port(), "/baked/asset%20one.glb");
  EXPECT_EQ(file.status, 200);
  EXPECT_NE(file.headers.find("Content-Type: model/gltf-binary"), std::string::npos);
  EXPECT_EQ(file.body, test::ReadAll(glb));
  EXPECT_NE(file.headers.find("Content-Length: " + std::to_string(fs::file_size(glb))),
            std::string::npos);

  const HttpReply three = Get(view.port(), "/node_modules/three/build/three.module.js");
  EXPECT_EQ(three.status, 200);
  EXPECT_EQ(three.body.size(),
            fs::file_size(kSource / "web/node_modules/three/build/three.module.js"));
  const HttpReply wasm =
      Get(view.port(), "/node_modules/three/examples/jsm/libs/draco/draco_decoder.wasm");
  EXPECT_EQ(wasm.status, 200);
  EXPECT_NE(wasm.headers.find("Content-Type: application/wasm"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ViewServer, RefusesTraversalOtherFilesAndMethods) {
  REQUIRE_WEB_NPM();
  const fs::path dir = test::MakeTempDir("view");
  const fs::path glb = WriteAsset(dir, "a.glb", true);
  ViewProcess view({glb.string(), "--port", "0"});
  ASSERT_GT(view.port(), 0) << view.url();
  const int p = view.port();
  // Traversal, raw and percent-encoded, and hidden files: 403 before any file access.
  for (const char* t :
       {"/../CMakeLists.txt", "/src/../../CMakeLists.txt", "/%2e%2e/CMakeLists.txt",
        "/%2E%2E%2F%2E%2E%2Fetc/passwd", "/node_modules/three/../../package.json", "/.git/config",
        "/src/%2e%2e%2f%2e%2e%2fREADME.md", "/a%5c..%5cb", "/a%00b"}) {
    const HttpReply r = Get(p, t);
    EXPECT_EQ(r.status, 403) << t;
    EXPECT_EQ(r.body.find("cmake_minimum_required"), std::string::npos) << t;
  }
  // Only three's build/ and examples/jsm/ of node_modules; nothing else of the tree.
  for (const char* t : {"/nope.html", "/node_modules/playwright-core/package.json",
                        "/node_modules/three/package.json", "/node_modules/", "/baked/other.glb",
                        "/src/", "/CMakeLists.txt"})
    EXPECT_EQ(Get(p, t).status, 404) << t;
  EXPECT_EQ(Raw(p, "POST / HTTP/1.1\r\nContent-Length: 0\r\n\r\n").status, 405);
  EXPECT_EQ(Raw(p, "HEAD / HTTP/1.1\r\n\r\n").status, 405);
  EXPECT_EQ(Raw(p, "GARBAGE\r\n\r\n").status, 400);
  EXPECT_EQ(Get(p, "/%zz").status, 400);
  EXPECT_EQ(Get(p, "no-slash").status, 400);
  EXPECT_EQ(Raw(p, "GET /" + std::string(20000, 'a') + " HTTP/1.1\r\n\r\n").status, 431);
  // Still serving after all that.
  EXPECT_EQ(Get(p, "/").status, 200);
  fs::remove_all(dir);
}

TEST(ViewServer, CommandLineErrors) {
  const fs::path dir = test::MakeTempDir("view");
  test::CliResult r = test::RunBinary({"view", (dir / "missing.glb").string(), "--port", "0"});
  EXPECT_EQ(r.code, 2) << r.err;
  const fs::path glb = WriteAsset(dir, "a.glb", true);
  r = test::RunBinary({"view", glb.string(), "--port", "0", "--web-dir", dir.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("index.html"), std::string::npos) << r.err;
  r = test::RunBinary({"view", glb.string(), "--host", "not-an-address"});
  EXPECT_EQ(r.code, 1) << r.err;
  r = test::RunBinary({"view", glb.string(), "--port", "70000"});
  EXPECT_EQ(r.code, 1) << r.err;
  fs::remove_all(dir);
}

// Installed layout: <prefix>/bin/stereotoon finds <prefix>/share/stereotoon/web before the
// source tree's web/ (the install rule of tools/CMakeLists.txt puts it there).
TEST(ViewServer, PrefersTheInstalledViewerBesideTheBinary) {
  const fs::path prefix = test::MakeTempDir("view_prefix");
  fs::create_directories(prefix / "bin");
  const fs::path web = prefix / "share/stereotoon/web";
  fs::create_directories(web / "node_modules/three/build");
  std::ofstream(web / "index.html") << "installed viewer";
  std::ofstream(web / "node_modules/three/build/three.module.js") << "// three";
  fs::copy_file(STEREOTOON_BINARY, prefix / "bin/stereotoon");
  const fs::path glb = WriteAsset(prefix, "a.glb", true);
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    close(out[1]);
    const std::string bin = (prefix / "bin/stereotoon").string(), file = glb.string();
    execl(bin.c_str(), bin.c_str(), "view", file.c_str(), "--port", "0", "-q", nullptr);
    _exit(127);
  }
  close(out[1]);
  std::string line;
  pollfd p{out[0], POLLIN, 0};
  while (line.find('\n') == std::string::npos && poll(&p, 1, 20000) > 0) {
    char c[256];
    const ssize_t n = read(out[0], c, sizeof c);
    if (n <= 0) break;
    line.append(c, static_cast<std::size_t>(n));
  }
  close(out[0]);
  std::smatch m;
  const std::string first = line.substr(0, line.find('\n'));
  const bool ok = std::regex_search(first, m, std::regex(R"(^http://127\.0\.0\.1:(\d+)/)"));
  EXPECT_TRUE(ok) << first;
  if (ok) {
    EXPECT_EQ(Get(std::stoi(m[1]), "/").body, "installed viewer");
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  fs::remove_all(prefix);
}

TEST(ViewServer, ServesAFileItsReaderRejectsSoThePageCanShowTheError) {
  REQUIRE_WEB_NPM();
  const fs::path dir = test::MakeTempDir("view");
  const fs::path bad = dir / "bad.glb";
  std::ofstream(bad, std::ios::binary) << "glTF but not really";
  ViewProcess view({bad.string(), "--port", "0", "-q"});
  ASSERT_GT(view.port(), 0) << view.url();
  EXPECT_EQ(Get(view.port(), "/baked/bad.glb").body, "glTF but not really");
  fs::remove_all(dir);
}

// ---- the JS port of the interpolation and of the stereo rig -------------------------------

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
nlohmann::json ColumnMajor(const Eigen::Matrix4d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) j.push_back(m(r, c));
  return j;
}

TEST(JsPort, FrameStateAndStereoRigMatchTheReference) {
  const fs::path dir = test::MakeTempDir("jsport");
  BakedAsset a = test::MakeAsset(test::Icosphere(1.0, 2), 4);
  // A tilted up vector and a far keyframe so that slerp, distance and up all move.
  a.keyframes[2].camera.up = Eigen::Vector3d(0.3, 1.0, -0.2);
  a.keyframes[3].camera.eye *= 1.7;
  a.keyframes[3].camera.target = Eigen::Vector3d(0.1, -0.2, 0.05);
  a.keyframes[3].ipd *= 2;
  // Keyframes 1 and 2 on an animation's pose (issue 22): the frame's pose is the nearer one's.
  a.keyframes[1].animation = 0;
  a.keyframes[2].animation = 1;
  BakeWriteOptions o;
  o.draco = false;  // node reads the accessors directly; same vertex order as the asset
  Result<std::vector<std::uint8_t>> bytes = EncodeGlb(a, o);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  const fs::path glb = dir / "port.glb";
  std::ofstream(glb, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes->data()),
             static_cast<std::streamsize>(bytes->size()));
  Result<BakedAsset> decoded = ReadBakedFile(glb);
  ASSERT_TRUE(decoded.ok()) << decoded.status().message();
  const Bounds bounds = AssetBounds(*decoded);

  nlohmann::json cases = nlohmann::json::array();
  for (double t :
       {-1.0, 0.0, 0.1, 0.25, 0.3, 0.5, 0.62, 0.7499, 0.75, 1.0, 1.2, 1.4999, 1.5, 3.0}) {
    const FrameState f = FrameAtTime(*decoded, t);
    nlohmann::json j;
    j["time"] = t;
    j["eye"] = Vec(f.camera.eye);
    j["target"] = Vec(f.camera.target);
    j["up"] = Vec(f.camera.up);
    j["fov_y_deg"] = f.camera.fov_y_deg;
    j["ipd"] = f.ipd;
    j["convergence"] = f.convergence;
    j["toon_threshold"] = f.toon_threshold;
    j["aggressiveness"] = f.aggressiveness;
    j["bright_color"] = Vec(f.bright_color);
    j["dark_color"] = Vec(f.dark_color);
    j["light"] = Vec(f.light);
    j["light_initial"] = Vec(f.light_initial);
    j["nearest_keyframe"] = f.nearest_keyframe;
    j["animation"] = f.animation;
    j["shading_offset"] = f.shading_offset;
    j["ridge_threshold"] = f.ridge_threshold;
    const StereoRig rig = FrameRig(f, bounds);
    for (double aspect : {1.0, 1.75}) {
      nlohmann::json eyes;
      for (auto [name, e] :
           {std::pair{"left", Eye::kLeft}, {"center", Eye::kCenter}, {"right", Eye::kRight}}) {
        const EyeView v = rig.View(e, aspect);
        eyes[name] = {{"position", Vec(v.position)},
                      {"view", ColumnMajor(v.view)},
                      {"projection", ColumnMajor(v.projection)}};
      }
      j["eyes"].push_back({{"aspect", aspect}, {"views", eyes}});
    }
    cases.push_back(j);
  }
  const fs::path expected = dir / "expected.json";
  std::ofstream(expected) << cases.dump();
  const std::string cmd = "node '" + (kSource / "tests/web/check_port.mjs").string() + "' '" +
                          glb.string() + "' '" + expected.string() + "' > '" +
                          (dir / "log").string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = test::ReadAll(dir / "log");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  std::cout << log;
  fs::remove_all(dir);
}

// The toon rule has one GLSL port (shaders/toon.frag) and one three.js port
// (web/src/materials.js): the same function text, so the viewer cannot drift from the
// reference renderer (tests/toon/test_toon_gl.cpp holds the GL image equal to the CPU one).
// The text of the function starting with `signature` (up to its closing brace at a line
// start), whitespace removed; empty when absent.
std::string PortedFunction(const std::string& text, const std::string& signature) {
  const std::size_t a = text.find(signature);
  if (a == std::string::npos) return std::string();
  const std::size_t b = text.find("\n}", a);
  std::string f = text.substr(a, b + 2 - a), out;
  for (char c : f)  // whitespace-insensitive
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') out += c;
  return out;
}

TEST(JsPort, ToonRuleIsTheSameFunctionAsTheReferenceShader) {
  auto rule = [](const std::string& text) { return PortedFunction(text, "bool toonBright("); };
  const std::string frag = rule(test::ReadAll(kSource / "shaders/toon.frag"));
  const std::string js = rule(test::ReadAll(kSource / "web/src/materials.js"));
  ASSERT_FALSE(frag.empty()) << "shaders/toon.frag has no toonBright";
  EXPECT_EQ(frag, js);
  EXPECT_NE(frag.find("normalize(light-position)"), std::string::npos) << frag;
}

// The albedo rule (lib/toon/surface_albedo.h ToonShown, issue 21) likewise: one GLSL port, one
// three.js port, the same text (tests/gltf/test_gltf_albedo.cpp holds GL equal to the CPU).
TEST(JsPort, AlbedoRuleIsTheSameFunctionAsTheReferenceShader) {
  auto rule = [](const std::string& text) { return PortedFunction(text, "vec3 toonShown("); };
  const std::string frag = rule(test::ReadAll(kSource / "shaders/toon.frag"));
  const std::string js = rule(test::ReadAll(kSource / "web/src/materials.js"));
  ASSERT_FALSE(frag.empty()) << "shaders/toon.frag has no toonShown";
  EXPECT_EQ(frag, js);
  EXPECT_NE(frag.find("returntone*albedo;"), std::string::npos) << frag;
}

// The skin normal rule (lib/anim/pose_vertices.cpp, issue 22): the reference renderer's GPU
// pose (shaders/skin.vert) and the viewer's (web/src/materials.js) share one text;
// tests/anim/test_gpu_pose.cpp holds the GPU render equal to the CPU pose.
TEST(JsPort, SkinNormalRuleIsTheSameFunctionAsTheReferenceShader) {
  auto rule = [](const std::string& text) { return PortedFunction(text, "vec3 skinNormal("); };
  const std::string vert = rule(test::ReadAll(kSource / "shaders/skin.vert"));
  const std::string js = rule(test::ReadAll(kSource / "web/src/materials.js"));
  ASSERT_FALSE(vert.empty()) << "shaders/skin.vert has no skinNormal";
  EXPECT_EQ(vert, js);
  EXPECT_NE(vert.find("cross(a[1],a[2])"), std::string::npos) << vert;
}

}  // namespace
}  // namespace st
