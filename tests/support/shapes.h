#pragma once
// Analytic test surfaces, generated in memory (tests and benchmarks only).
// All closed shapes are wound counter-clockwise seen from outside.

#include <functional>

#include "mesh/mesh.h"

namespace st::test {

// Icosahedron subdivided `levels` times, projected on the sphere: 20·4^levels triangles.
Mesh Icosphere(double radius, int levels);
// Torus around +Z: major radius R, minor r; nu samples around the axis, nv around the tube.
// Vertex (i, j) at angles u = 2πi/nu, v = 2πj/nv: ((R + r cos v) cos u, (R + r cos v) sin u, r sin v).
Mesh Torus(double R, double r, int nu, int nv);
// Icosphere scaled by (a, b, c).
Mesh Ellipsoid(double a, double b, double c, int levels);
// Open cylinder around +Z, radius r, from z = -h/2 to h/2: nu around, nz rings (nz+1 rows).
Mesh Cylinder(double r, double h, int nu, int nz);
// Flat grid in the z = 0 plane, [-s/2, s/2]², n×n quads split in two; optional height field.
Mesh Grid(double s, int n, const std::function<double(double, double)>& height = nullptr);
// Sphere with smooth concave dents: each dent at unit direction d pushes the surface in by
// depth·(1 − (angle/width)²)² within `width` radians of d.
struct Dent {
  Eigen::Vector3d dir;
  double width;
  double depth;
};
Mesh DentedSphere(double radius, int levels, const std::vector<Dent>& dents);
// The thesis' multi-dent sphere (Fig. 4.7, §4.3) generated: `count` dents spread evenly over
// the unit sphere (Fibonacci directions, turned by a seeded rotation), widths 0.30–0.45 rad
// and depths 0.08–0.14 drawn from a seeded LCG (the same mesh on every platform). No single
// light puts a shading line on every dent; the offsets have to.
Mesh MultiDentSphere(int levels, int count, unsigned seed);

// Moves every vertex by a deterministic pseudo-random offset of up to `amount` (seeded).
void Jitter(Mesh& mesh, double amount, unsigned seed);

}  // namespace st::test
