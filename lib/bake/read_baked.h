#pragma once
// The bake stage's manual, part 3: the one reader of baked files, used by `inspect`,
// `render` and `verify` (issue 8; docs/format.md). Accepts what write_baked.h writes: .glb
// with or without KHR_draco_mesh_compression, and .drc. The file kind is told by its first
// bytes ("glTF" or "DRACO"), not by its extension.
//
// Everything read is checked before use: GLB header and chunk lengths, JSON types, every
// index (accessor, bufferView, primitive, Draco unique id) and every byte range against the
// buffer, counts against each other, the format version, and finally ValidateBakedAsset.
// Any problem is Code::kInvalidInput naming the file, the element and what is wrong.
//
// The returned asset has the file's vertex order (for Draco files: the decoder's order).

#include <filesystem>
#include <string>
#include <string_view>

#include "bake/baked_asset.h"
#include "core/status.h"

namespace st {

enum class BakedContainer { kGlb, kDrc };

// What the file looked like, beyond the asset (for inspect).
struct BakedFileInfo {
  BakedContainer container = BakedContainer::kGlb;
  bool draco = false;          // mesh stored as a Draco bitstream (always true for .drc)
  std::size_t file_bytes = 0;  // whole file
  std::size_t mesh_bytes = 0;  // the Draco bitstream, or the uncompressed mesh bufferViews
};

// True when the bytes start like a file this reader understands.
bool LooksLikeBakedFile(std::string_view bytes);

// `name` is used in messages only (usually the path).
Result<BakedAsset> ReadBaked(std::string_view bytes, const std::string& name,
                             BakedFileInfo* info = nullptr);
Result<BakedAsset> ReadBakedFile(const std::filesystem::path& path, BakedFileInfo* info = nullptr);

}  // namespace st
