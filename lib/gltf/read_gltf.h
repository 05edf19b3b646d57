#pragma once
// The glTF stage's manual, part 2: the reader (issue 21; docs/gltf.md). glTF 2.0 `.gltf`
// (external files and data: URIs for buffers and images) and `.glb`; parsed with tinygltf
// (tiny_gltf_ns.h; why in docs/dependencies.md), geometry decoded by our own code so every
// count is checked against the bytes before anything is allocated:
//
// - GLB: magic, version 2, declared length within the file, JSON chunk first;
// - JSON: nesting depth at most kGltfMaxJsonDepth, valid UTF-8, an object;
// - extensionsRequired: every entry must be one we implement (kGltfSupportedExtensions),
//   else Code::kInvalidInput naming it;
// - accessors: component type, type, count against the reader's budget (ReadOptions, as the
//   mesh readers), byte ranges (offset, stride, count) inside the bufferView and the buffer,
//   sparse substitution ranges and indices, normalized integers mapped as the specification
//   says (KHR_mesh_quantization), POSITION and NORMAL finite;
// - indices in range of the primitive's vertex count, all attributes of a primitive with the
//   same count; KHR_draco_mesh_compression bitstreams pre-parsed (bake/read_baked.h
//   CheckDracoBitstream) before libdraco decodes them;
// - nodes: indices in range, no cycles, no node with two parents; images whose bytes cannot
//   be found.
// Every problem: Code::kInvalidInput, "<file>: <element>: <what is wrong>: <what to do>".
// Points and lines primitives are kept in the document but not decoded (not analysed).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/read_mesh.h"

namespace st {

inline constexpr int kGltfMaxJsonDepth = 64;

// The extensions the reader interprets (an extensionsRequired entry outside this list is
// refused); extensions that are only *used* pass through untouched whatever they are.
inline constexpr const char* kGltfSupportedExtensions[] = {
    "KHR_draco_mesh_compression", "KHR_mesh_quantization", "KHR_texture_transform",
    "KHR_materials_unlit"};

// .gltf or .glb (case-insensitive).
bool IsGltfPath(const std::filesystem::path& path);

// True when the bytes are a glTF document (.glb container and JSON, or JSON text, that parse)
// and not one of our own baked files (bake/read_baked.h: a scene whose extras.stereotoon has
// "mesh"). `inspect` uses it to choose between the two readers.
bool LooksLikeGltfDocument(std::string_view bytes);

// `base_dir` resolves relative URIs (the document's folder); `name` is for messages.
Result<GltfAsset> ReadGltf(std::string_view bytes, const std::string& name,
                           const std::filesystem::path& base_dir, const ReadOptions& limits = {});
Result<GltfAsset> ReadGltfFile(const std::filesystem::path& path, const ReadOptions& limits = {});

// The files a glTF document references (external buffers and images; not data: URIs),
// resolved against its folder, without decoding geometry: for output-equals-input checks
// and build-system depfiles. Code::kInvalidInput when the document cannot be parsed.
Result<std::vector<std::filesystem::path>> GltfReferencedFiles(const std::filesystem::path& path);

}  // namespace st
