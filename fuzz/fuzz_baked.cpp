// libFuzzer target: the baked-file reader, .glb and .drc (issue 11): GLB header and chunks,
// glTF JSON, accessors, the Draco pre-parse and bitstream.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bake/read_baked.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Keep the fuzzer inside its memory limit: without a budget a 1 MB input may declare
  // (and the Draco decoder then allocate for) up to 200 M triangles.
  st::ReadOptions budget;
  budget.max_vertices = 1u << 20;
  budget.max_faces = 1u << 21;
  (void)st::ReadBaked(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.glb",
                      nullptr, budget);
  return 0;
}
