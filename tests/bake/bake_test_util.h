#pragma once
// Shared by the bake tests: a realistic asset on an analytic shape, vertex matching after
// Draco's renumbering, and the documented per-attribute tolerances.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bake/baked_asset.h"
#include "bake/write_baked.h"
#include "mesh/mesh.h"

namespace st::test {

// Curvature from lib/curvature on `mesh`, `keyframes` keyframes with synthetic offsets,
// thresholds and a few polylines of each kind.
BakedAsset MakeAsset(const Mesh& mesh, int keyframes);

// For every vertex of `decoded`, the index of the vertex of `original` at the nearest
// position; -1 when none lies within `tol` (Euclidean).
std::vector<int> MatchVertices(const BakedAsset& original, const BakedAsset& decoded, double tol);

// The largest component range (max − min over vertices, max over components) of a flat
// array of n × comps floats: the range Draco quantizes over.
double ComponentRange(const float* data, std::size_t n, int comps);

// The documented bound (docs/format.md "Precision") on |decoded − stored| per component.
double Tolerance(const BakedAsset& a, const std::string& name, double range,
                 const BakeWriteOptions& o);

}  // namespace st::test
