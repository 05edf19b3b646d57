#pragma once
// The GLB container (glTF 2.0 §4.4), shared by the baked-file writer (write_baked.h) and the
// enriched-document writer (lib/gltf): 12-byte header, the JSON chunk padded with spaces,
// the BIN chunk (when not empty) padded with zeros, both to 4 bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace st {

// Code::kProcessing when the file would exceed the format's 4 GiB.
Result<std::vector<std::uint8_t>> AssembleGlb(std::string json, std::vector<std::uint8_t> bin);

}  // namespace st
