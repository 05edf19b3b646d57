#pragma once
// The mesh stage's manual: the plain triangle mesh every later stage reads.
//
// - `positions` has one entry per vertex record of the input file, in file order. Later
//   stages, the curvature CSV and the baked file identify vertices by this index.
// - `normals` is empty, or holds exactly one unit normal per vertex when the file gives
//   one per vertex (OBJ `vn` used consistently, PLY nx/ny/nz).
// - `triangles` index `positions`, counter-clockwise seen from outside (outward normals).
// - `triangle_source[t]` says where triangle t came from, for messages: the 1-based line
//   number in text files, the 0-based face element index in binary files.
// Units are those of the file; nothing is normalised. Coordinates are double so that
// curvature on 1e-4-sized features (scans in metres) keeps its digits.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace st {

using Tri = std::array<std::uint32_t, 3>;

struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> normals;
  std::vector<Tri> triangles;
  std::vector<std::uint32_t> triangle_source;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  bool has_normals() const { return !normals.empty() && normals.size() == positions.size(); }
};

// Axis-aligned bounds of the referenced vertices (all vertices when none is referenced).
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  // Radius of the sphere around center() that holds the box: half its diagonal.
  double radius() const { return 0.5 * (max - min).norm(); }
};
Bounds ComputeBounds(const Mesh& mesh);

}  // namespace st
