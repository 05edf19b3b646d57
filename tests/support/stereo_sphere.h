#pragma once
// A stereo scene for the matcher tests (tests/depth, tests/light): a sphere of radius 1 at the
// origin (icosphere level 5, analytic normals and curvature) seen from +Z at distance 4 through
// a rig converged at 3.3 — inside the sphere's depth range 3..4, so disparities have both signs
// and, with a wide ipd (0.4), span several pixels — and both eyes' G-buffers at size × size.
// Header-only: the tests that include it link st_gbuffer (GL).

#include <Eigen/Core>

#include "gbuffer/gbuffer.h"
#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "mesh/mesh.h"
#include "support/shapes.h"
#include "view/camera.h"

namespace st::test {

struct StereoSphere {
  Mesh mesh = Icosphere(1.0, 5);
  SurfaceFields fields = SphereFields(mesh, Eigen::Vector3d::Zero(), 1.0);
  StereoRig rig;
  GBuffer left, right;
  StereoSphere(int size, double ipd) {
    Keyframe k;
    k.eye = Eigen::Vector3d(0, 0, 4);
    rig.center = MakeCamera(k, ComputeBounds(mesh));
    rig.ipd = ipd;
    rig.convergence = 3.3;
    left = Render(Eye::kLeft, size);
    right = Render(Eye::kRight, size);
  }

 private:
  GBuffer Render(Eye e, int size) const {
    Result<GBuffer> g = RenderGBuffer(mesh, fields.normal, fields.k, rig.View(e, 1.0), size, size);
    EXPECT_TRUE(g.ok()) << g.status().message();
    return g.ok() ? std::move(*g) : GBuffer{};
  }
};

}  // namespace st::test
