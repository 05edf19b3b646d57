#pragma once
// Line clustering into strokes ("snakes", thesis §4.2.1, Listing 4.4, Figs. 4.9 and 4.11).
// Segments are taken in order; each one is compared with the open ends (head, tail) of the
// existing snakes in SCREEN SPACE:
//   - no end within `join_distance_px` of either endpoint: the segment starts a new snake;
//   - one endpoint near an end: the snake grows by the segment's other endpoint;
//   - both endpoints near ends of two different snakes: the segment joins them (Fig. 4.9);
//   - both near the head and the tail of the same snake: the snake is closed and takes part
//     in no later join.
// Each endpoint takes its NEAREST open end (ties: the lower node index), and the two
// endpoints never take the same end (the closer endpoint gets it). Joined endpoints merge
// into the snake's existing vertex. Open ends are kept in a hash grid of cell size
// join_distance_px, so the cost is linear in the number of segments (the thesis compares
// each segment with every snake). Then every interior vertex (all vertices of a closed
// snake) is set to the average of its two neighbours, `smooth_iterations` times, in world
// space (the thesis' Laplacian step); finally snakes with fewer than `min_vertices` vertices
// are dropped (thesis: 10, likely noise).
//
// Projection: pixel coordinates of p are ((ndc.x + 1)/2 · width, (1 − ndc.y)/2 · height)
// with ndc = (VP·p).xyz / w (camera.h conventions, row 0 at the top). Points behind the eye
// (w <= 0) join nothing. Deterministic: same segments in the same order, same strokes.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "lines/apparent_ridges.h"

#include "view/camera.h"  // ProjectToPixels

namespace st {

struct StrokeOptions {
  Eigen::Matrix4d view_projection = Eigen::Matrix4d::Identity();  // projection · view
  int width = 1024;                                               // viewport, pixels
  int height = 1024;
  double join_distance_px = 2.0;  // endpoints closer than this (<=) join; >= 0
  int smooth_iterations = 1;      // Laplacian passes over interior vertices
  int min_vertices = 10;          // strokes with fewer vertices are removed (thesis: 10)
};

struct Stroke {
  std::vector<Eigen::Vector3d> points;  // world space, after smoothing
  std::vector<double> strength;         // faded strength per vertex (apparent_ridges.h)
  bool closed = false;                  // last vertex connects back to the first
};

struct StrokeSet {
  std::vector<Stroke> strokes;  // kept strokes, in order of their first node
  std::size_t removed = 0;      // strokes dropped for having < min_vertices
  std::size_t closed = 0;       // kept strokes that are closed loops
};

StrokeSet ClusterStrokes(std::span<const RidgeSegment> segments, const StrokeOptions& options);

}  // namespace st
