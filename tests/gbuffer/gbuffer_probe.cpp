// Prints the hash of the probe scene's G-buffer (see probe_scene.h). Exit 3 on GL failure.
#include <cstdio>

#include "gbuffer/probe_scene.h"

int main() {
  st::Result<st::GBuffer> g = st::test::RenderProbeScene();
  if (!g.ok()) {
    std::fprintf(stderr, "error: %s\n", g.status().message().c_str());
    return 3;
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(st::test::HashGBuffer(*g)));
  return 0;
}
