#pragma once
// The center-eye G-buffer: the per-pixel data every image-space stage works on (thesis
// §4.5.2). Plain data, no GL: lib/gl renders it, and tests build synthetic ones on the CPU.
//
// Layout: row-major, row 0 is the TOP row of the image (the order Hoshen–Kopelman scans,
// thesis §4.5.3); pixel i = y * width + x. A pixel is background when triangle[i] < 0; all
// other arrays hold zeros there.
// Units: world units of the mesh for position and depth; normal is unit length.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace st {

struct GBuffer {
  int width = 0;
  int height = 0;
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();  // center eye, world space
  std::vector<Eigen::Vector3f> position;          // world-space surface point
  std::vector<Eigen::Vector3f> normal;  // world-space unit normal (interpolated vertex normal)
  std::vector<float> k_smooth;          // K_smooth interpolated from the vertices
  std::vector<float> depth;             // linear view-space depth along the view axis (> 0)
  std::vector<std::int32_t> triangle;   // triangle index into the mesh, -1 = background
  // 1 where the visible surface is a back face (inside of an open shell seen through an
  // opening); its normal is flipped to face the eye (render_gbuffer.h).
  std::vector<std::uint8_t> back_facing;
  // The matrices it was rendered with (camera.h conventions), to project vertices onto it.
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
  bool covered(std::size_t i) const { return triangle[i] >= 0; }
  void Resize(int w, int h) {
    width = w;
    height = h;
    const std::size_t n = pixel_count();
    position.assign(n, Eigen::Vector3f::Zero());
    normal.assign(n, Eigen::Vector3f::Zero());
    k_smooth.assign(n, 0.f);
    depth.assign(n, 0.f);
    triangle.assign(n, -1);
    back_facing.assign(n, 0);
  }
};

}  // namespace st
