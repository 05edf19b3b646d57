#pragma once
// Animated GIF (GIF89a) with giflib: previews of a keyframe sequence or an animation
// (`render --frames N`, README and CI artefacts). One global palette of 256 colours chosen by
// giflib's median-cut quantizer over every frame together (colours do not flicker between
// frames), a Graphics Control Extension per frame with the delay, and the NETSCAPE2.0 loop
// extension. No timestamps or comments: the same frames give the same bytes.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/status.h"
#include "image/image.h"

namespace st {

struct GifOptions {
  int delay_cs = 4;    // per frame, in hundredths of a second (4 = 25 frames/s)
  int loop_count = 0;  // 0 = loop forever
};

// Encodes RGB or RGBA frames of one size (alpha ignored). Code::kProcessing when the frames
// are empty or differ in size, or giflib fails.
Result<std::vector<std::uint8_t>> EncodeAnimatedGif(const std::vector<Image8>& frames,
                                                    const GifOptions& options);
// Encodes and writes through WriteFileAtomic (Code::kOutput on a write failure).
Status WriteAnimatedGif(const std::filesystem::path& path, const std::vector<Image8>& frames,
                        const GifOptions& options);

// Decodes every frame of a GIF as RGB (for tests and `inspect`); frame disposal is not
// applied, each frame is its own full image. Code::kInvalidInput naming `name`.
Result<std::vector<Image8>> DecodeGifFrames(const std::vector<std::uint8_t>& bytes,
                                            const std::string& name);

}  // namespace st
