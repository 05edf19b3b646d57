// Prints the hash of the probe scene's G-buffer (see probe_scene.h). Exit 3 on GL failure.
// With --warm-up, WarmUpGBufferRenderer runs first (on its own thread) and the probe scene is
// rendered on the main thread after it, as the pipeline does.
#include <cstdio>
#include <cstring>

#include "gbuffer/probe_scene.h"
#include "gbuffer/render_gbuffer.h"

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--warm-up") == 0) {
    const st::Status s = st::WarmUpGBufferRenderer().get();
    if (!s.ok()) {
      std::fprintf(stderr, "error: %s\n", s.message().c_str());
      return 3;
    }
  }
  st::Result<st::GBuffer> g = st::test::RenderProbeScene();
  if (!g.ok()) {
    std::fprintf(stderr, "error: %s\n", g.status().message().c_str());
    return 3;
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(st::test::HashGBuffer(*g)));
  return 0;
}
