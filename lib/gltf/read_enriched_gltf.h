#pragma once
// Reading our enriched glTF output back (write_enriched_gltf.h) as the bake stage's asset, so
// `render`, `verify` and `view` work on it like on a baked file: the analysed primitives of
// the default scene in world space (gltf_scene_mesh.h), our attributes from each primitive
// (a mesh used by several nodes repeats its first instance's values), NORMAL transformed
// to world space (area-weighted normals where a primitive has none), the keyframes and
// their lines from the scene extras (docs/gltf.md "Output"). `albedo`, when given, receives
// the document's model colour per triangle of the asset (gltf_albedo.h; empty when it has
// none, and always for our own baked files, which carry no material).

#include <filesystem>
#include <string>
#include <string_view>

#include "bake/baked_asset.h"
#include "core/status.h"
#include "mesh/read_mesh.h"
#include "toon/surface_albedo.h"

namespace st {

// True when the bytes are a glTF document carrying our enriched-output record.
bool LooksLikeEnrichedGltf(std::string_view bytes);

Result<BakedAsset> ReadEnrichedGltf(std::string_view bytes, const std::string& name,
                                    const std::filesystem::path& base_dir,
                                    const ReadOptions& limits = {},
                                    SurfaceAlbedo* albedo = nullptr);

// Area-weighted vertex normals of `mesh` (unit; +Z where a vertex has no area): what the
// reader uses when the document has no NORMAL.
void ComputeAreaWeightedNormals(const Mesh& mesh, std::vector<Eigen::Vector3f>& out);

// The one entry for commands that take a bake: an enriched glTF or a baked .glb/.drc
// (bake/read_baked.h).
Result<BakedAsset> ReadAnyBakedFile(const std::filesystem::path& path,
                                    const ReadOptions& limits = {},
                                    SurfaceAlbedo* albedo = nullptr);

}  // namespace st
