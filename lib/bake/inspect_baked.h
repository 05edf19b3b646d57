#pragma once
// `inspect` of a baked file (interfaces.md "inspect --json"; docs/format.md "inspect"):
// container, compression, versions, counts, every attribute (name, glTF type, count,
// decoded min/max per component) and every keyframe record with its line counts.

#include <nlohmann/json.hpp>
#include <string>

#include "bake/baked_asset.h"
#include "bake/read_baked.h"

namespace st {

nlohmann::ordered_json InspectBaked(const BakedAsset& asset, const BakedFileInfo& info);

// The same as a short human-readable text (`inspect` without --json), `name` on top.
std::string InspectBakedText(const nlohmann::ordered_json& inspect, const std::string& name);

}  // namespace st
