#pragma once
// Sampling glTF animation channels at a time t (glTF 2.0 §3.11 "Animations", Appendix C
// "Interpolation"):
// - t before the first key gives the first value, after the last key the last value;
// - STEP: the value of the last key at or before t;
// - LINEAR: component-wise lerp; rotations by slerp along the shorter arc (q and −q are one
//   rotation);
// - CUBICSPLINE: Hermite spline with the stored tangents scaled by the key interval
//   t_{k+1} − t_k; rotations are normalised afterwards.
// Deterministic: pure functions of the data, double arithmetic.

#include <string>
#include <vector>

#include "anim/animation.h"
#include "core/status.h"

namespace st::anim {

// Checks a sampler against the spec before it is sampled: ≥ 1 key (≥ 2 for CUBICSPLINE),
// finite times ≥ 0 and strictly increasing, values sized for `width` and the
// interpolation, width matching the path (3, 4, 3, or ≥ 1 for weights). `where` names the
// element in the message ("animations[0].samplers[2]").
Status ValidateSampler(const Sampler& sampler, Path path, const std::string& where);

// Checks every channel (node and sampler indices, path width) and sampler of `animation`
// for a scene of `node_count` nodes.
Status ValidateAnimation(const Animation& animation, int node_count, const std::string& where);

// The value of `sampler` at time t: `width` doubles (a unit quaternion x,y,z,w for
// rotations). Precondition: ValidateSampler passed.
std::vector<double> SampleAt(const Sampler& sampler, Path path, double t);

// [first key, last key] over every sampler of the animation ([0, 0] when it has none).
double AnimationStart(const Animation& animation);
double AnimationEnd(const Animation& animation);

}  // namespace st::anim
