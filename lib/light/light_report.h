#pragma once
// The light stage's part of a bake report keyframe entry (interfaces.md, "Bake report"):
// time, solver, iterations, light_initial, light, segments [{id, pixels, ratio_initial,
// ratio}], in_range_initial, in_range; plus this stage's extras evaluations, light_last,
// in_range_last. Fields of later stages (ratio_offsets, depth_mse*, lines) are added by them.

#include <nlohmann/json.hpp>

#include "light/optimize_light.h"

namespace st {

// `trace`: also write "trace" (per iterate: light and per-segment ratios) for plots.
nlohmann::json LightSolutionToJson(const LightSolution& solution, double time, bool trace = false);

}  // namespace st
