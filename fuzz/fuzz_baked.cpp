// libFuzzer target: the baked-file reader, .glb and .drc (issue 11): GLB header and chunks,
// glTF JSON, accessors, the Draco bitstream.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bake/read_baked.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)st::ReadBaked(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.glb");
  return 0;
}
