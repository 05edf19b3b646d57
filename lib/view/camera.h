#pragma once
// Cameras and the off-axis stereo rig (thesis §3.1, Fig. 3.2; §4.5.2 "the left and right
// eye use an off-axis camera transformation matrix"). Projection math only, no GL.
//
// Conventions (OpenGL): view space looks down -Z with +Y up and +X right; `depth` means the
// linear view-space distance along the view axis, -z_view > 0. Matrices are column-vector
// (p_clip = P · V · p_world) and map the frustum to NDC [-1,1]³.
//
// Stereo is off-axis, not toe-in (thesis §3.1, Fig. 3.3): both eyes look along the center
// eye's axis and sit at ∓ipd/2 along its right vector; each frustum is sheared horizontally
// so the two frusta share one window on the convergence plane at distance `convergence`. A
// point at depth z then has screen disparity x_right − x_left = ipd·(1/convergence − 1/z) in
// units of the window half-width per unit focal length: in pixels
//   disparity_px = (height / 2) · ipd · (1/convergence − 1/z) / tan(fov_y / 2)
// (zero on the convergence plane, crossed (< 0) in front of it, uncrossed (> 0) behind).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "mesh/mesh.h"

namespace st {

// One keyframe of the views file (interfaces.md "Views file"). Positions in world units.
// The animation a keyframe poses (views file `"animation": NAME_OR_INDEX`, docs/views.md):
// by name when `name` is non-empty, else by index. Resolved against the asset when it is
// loaded (a keyframe naming a missing animation is an input error there).
struct AnimationRef {
  std::string name;
  int index = -1;
};

struct Keyframe {
  double time = 0.0;  // seconds; with `animation`, the animation clock's time
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 3);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  double fov_y_deg = 40.0;
  Eigen::Vector3d light = Eigen::Vector3d(0, 0, 3);  // starting light position
  std::optional<AnimationRef> animation;              // none: the rest pose
};

// The look-at frame, the one definition every camera-like frame uses (MakeCamera, the light
// stage's keyframe frames, the renderer's frame interpolation): forward = unit(target − eye),
// right = unit(forward × up), up = right × forward (the given up made orthogonal).
// Precondition: eye != target, up not parallel to the view direction.
struct LookAtFrame {
  Eigen::Vector3d forward, right, up;
  // World → camera rotation: rows right, up, backward (−forward).
  Eigen::Matrix3d Rotation() const;
};
LookAtFrame MakeLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up);

// Pixel coordinates of a world point in a width × height image rendered with
// `view_projection` (= projection · view): x to the right, y down from the TOP row, pixel
// (i, j) covering [i, i+1) × [j, j+1) (gbuffer.h layout). False when the point is behind the
// eye (clip w <= 0) or the result is not finite. The one world→pixel projection.
bool ProjectToPixels(const Eigen::Matrix4d& view_projection, int width, int height,
                     const Eigen::Vector3d& p, Eigen::Vector2d& px);

// A perspective camera with near/far planes. Build it with MakeCamera.
struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 3);
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ();  // unit, eye -> target
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();        // unit, orthogonal to forward
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();     // unit, forward × up
  double fov_y_deg = 40.0;
  double near = 0.1;
  double far = 100.0;

  // World -> view (look-at).
  Eigen::Matrix4d ViewMatrix() const;
  // Symmetric perspective frustum for width/height = aspect.
  Eigen::Matrix4d ProjectionMatrix(double aspect) const;
  // Linear view-space depth of a world point (along forward).
  double Depth(const Eigen::Vector3d& p) const { return (p - eye).dot(forward); }
};

// Camera looking from keyframe.eye at keyframe.target. near/far bracket the mesh's bounding
// sphere along the view axis with 5% margin; near is at least 1e-4 · far so a camera inside
// the sphere still has a usable depth range. Preconditions (checked by the views parser):
// eye != target, up not parallel to the view direction, 0 < fov < 180.
Camera MakeCamera(const Keyframe& keyframe, const Bounds& bounds);

// The matrices of one eye: what a renderer needs.
struct EyeView {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world-space eye position
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ();  // view axis (depth direction)
};

enum class Eye { kLeft, kCenter, kRight };

struct StereoRig {
  Camera center;
  double ipd = 0.0;          // world units, distance between the two eyes
  double convergence = 1.0;  // world units, center eye -> convergence (zero-disparity) plane

  // Off-axis matrices of one eye for an image of width/height = aspect. kCenter has the
  // symmetric frustum of `center`.
  EyeView View(Eye eye, double aspect) const;
};

}  // namespace st
