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

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "bake/baked_asset.h"
#include "core/status.h"
#include "mesh/read_mesh.h"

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

// `name` is used in messages only (usually the path). `limits` is the input budget
// (mesh/read_mesh.h; default: the process-wide one, which `--max-triangles` sets): a file
// whose declared vertex or triangle counts exceed it is refused before anything is
// allocated for them. Draco bitstreams are pre-parsed (header, metadata, connectivity
// counts; CheckDracoBitstream below) before the decoder sees them, because the decoder
// allocates from declared counts without comparing them with the buffer.
Result<BakedAsset> ReadBaked(std::string_view bytes, const std::string& name,
                             BakedFileInfo* info = nullptr, const ReadOptions& limits = {});
Result<BakedAsset> ReadBakedFile(const std::filesystem::path& path, BakedFileInfo* info = nullptr,
                                 const ReadOptions& limits = {});

// A declared Draco triangle count above this many per byte after the connectivity header
// is refused as corrupt: no encoding is that dense (measured densest case and margin in
// docs/robustness.md "Limits"). It bounds what the decoder allocates by the file's size.
inline constexpr std::uint64_t kDracoMaxTrianglesPerByte = 1024;

// What the pre-parse of a Draco bitstream found (for tests and inspect).
struct DracoHeaderInfo {
  int version_major = 0, version_minor = 0;
  bool edgebreaker = false;  // else sequential
  std::uint64_t metadata_bytes = 0;
  std::uint64_t faces = 0;          // declared triangle count
  std::uint64_t vertices = 0;       // declared vertices (Edgebreaker: encoded + split symbols)
  std::uint64_t payload_bytes = 0;  // after the connectivity counts
};
// Checks a Draco bitstream before decoding: "DRACO", version 2.2 (what the writer makes),
// triangle mesh, the metadata walked with every length checked against the buffer, and the
// declared connectivity counts against `limits` and against what the remaining bytes can
// encode. Code::kInvalidInput (message without the file name) when anything is off.
Result<DracoHeaderInfo> CheckDracoBitstream(std::string_view bytes, const ReadOptions& limits);

}  // namespace st
