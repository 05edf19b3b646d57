// Curvature stage: Rusinkiewicz, "Estimating Curvatures and Their Derivatives on Triangle
// Meshes" (3DPVT 2004), as the thesis uses it (§3.4 for the sign of K that drives the
// segmentation, §4.5.1 for the curvature and its derivative that drive apparent ridges).
// docs/curvature.md is the long form of the decisions commented here.
//
// Structure: every pass is either per face (each face writes only its own slots) or per
// vertex (each vertex gathers the contributions of its faces, listed in increasing face
// index by a vertex->face adjacency built once). No scatter, no atomics, no floating-point
// reduction across threads: results are bit-identical for any thread count (lib/core/parallel.h).

#include "curvature/curvature.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/huge_page_scratch.h"
#include "core/huge_pages.h"
#include "mesh/mesh_adjacency.h"

namespace st {
namespace {

using Vec3 = Eigen::Vector3d;
using Index = std::int64_t;  // OpenMP loop counters

// Every pass hands out its iterations in chunks of this many to whichever thread is free
// (dynamic schedule) instead of one fixed half per thread: in the bake a second thread
// (the G-buffer warm-up) or another process shares the cores, and a static split waits
// for the thread the scheduler parked. Each iteration still writes only its own slots, so
// the results do not depend on which thread ran it.
constexpr int kChunk = 2048;

// Two lanes of doubles (GCC/Clang vector extension): +, -, *, / act on each lane alone, with
// the same IEEE operations as on a double, so a formula written once for T = double and for
// T = Lanes gives the same bits in every lane (no FMA contraction: the build targets x86-64
// without -march). Used to run two corners (or faces) of a pass side by side in SSE2 registers.
using Lanes = double __attribute__((vector_size(16)));

// x · y in the order Eigen's Vector3d::dot sums it with SSE2 ((x0 y0 + x1 y1) + x2 y2), for
// T = double or Lanes.
template <class T>
[[gnu::always_inline]] inline T Dot3(T x0, T x1, T x2, T y0, T y1, T y2) {
  return (x0 * y0 + x1 * y1) + x2 * y2;
}

// Fixed-size symmetric positive definite solve by Cholesky. Only the upper triangle
// (A[i][j], j >= i) is read, and every entry read is one the caller filled: this is where
// trimesh2's ldltdc shortcut went wrong (it read the lower triangle before filling it,
// biasing k1/k2 by ~7% on non-isosceles triangles), so we do not take shortcuts here.
// Returns false when a pivot falls below `rel_tol` times the largest diagonal entry: the
// least-squares system is rank-deficient for practical purposes (needle triangles).
template <int N>
bool SolveSpd(double (&A)[N][N], const double (&rhs)[N], double (&x)[N], double rel_tol) {
  double max_diag = 0;
  for (int i = 0; i < N; ++i) max_diag = std::max(max_diag, A[i][i]);
  if (!(max_diag > 0) || !std::isfinite(max_diag)) return false;
  const double tol = rel_tol * max_diag;
  double L[N][N] = {};
  for (int j = 0; j < N; ++j) {
    double d = A[j][j];
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > tol)) return false;
    L[j][j] = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double s = A[j][i];  // symmetric: A[i][j] == A[j][i], upper triangle filled
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      L[i][j] = s / L[j][j];
    }
  }
  double y[N];
  for (int i = 0; i < N; ++i) {
    double s = rhs[i];
    for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
    y[i] = s / L[i][i];
  }
  for (int i = N - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < N; ++k) s -= L[k][i] * x[k];
    x[i] = s / L[i][i];
  }
  return true;
}

// Both per-face normal-equation matrices below are tridiagonal and symmetric positive
// definite: solved by LDLᵀ (Thomas' algorithm) with N divisions and no square roots; every
// entry used is one the caller set. Same pivot test as SolveSpd.
template <int N>
bool SolveTridiagonalSpd(const double (&a)[N], const double (&b)[N - 1], const double (&rhs)[N],
                         double (&x)[N], double rel_tol) {
  double max_diag = 0;
  for (int i = 0; i < N; ++i) max_diag = std::max(max_diag, a[i]);
  if (!(max_diag > 0) || !std::isfinite(max_diag)) return false;
  const double tol = rel_tol * max_diag;
  double inv_d[N], l[N], y[N];
  double d = a[0];
  if (!(d > tol)) return false;
  inv_d[0] = 1 / d;
  y[0] = rhs[0];
  for (int i = 1; i < N; ++i) {
    l[i] = b[i - 1] * inv_d[i - 1];
    d = a[i] - l[i] * b[i - 1];
    if (!(d > tol)) return false;
    inv_d[i] = 1 / d;
    y[i] = rhs[i] - l[i] * y[i - 1];
  }
  x[N - 1] = y[N - 1] * inv_d[N - 1];
  for (int i = N - 2; i >= 0; --i) x[i] = y[i] * inv_d[i] - l[i + 1] * x[i + 1];
  return true;
}

// SolveTridiagonalSpd for two systems in Lanes: the same operations per lane; ok[l] is what
// the one-system solve would have returned for lane l (its x is then the same).
template <int N>
void SolveTridiagonalSpd2(const Lanes (&a)[N], const Lanes (&b)[N - 1], const Lanes (&rhs)[N],
                          Lanes (&x)[N], double rel_tol, bool (&ok)[2]) {
  Lanes max_diag = {0, 0};
  for (int i = 0; i < N; ++i)
    for (int l = 0; l < 2; ++l) max_diag[l] = std::max(max_diag[l], a[i][l]);
  for (int l = 0; l < 2; ++l) ok[l] = max_diag[l] > 0 && std::isfinite(max_diag[l]);
  const Lanes tol = rel_tol * max_diag;
  Lanes inv_d[N], lo[N], y[N];
  Lanes d = a[0];
  for (int l = 0; l < 2; ++l) ok[l] = ok[l] && d[l] > tol[l];
  inv_d[0] = 1.0 / d;
  y[0] = rhs[0];
  for (int i = 1; i < N; ++i) {
    lo[i] = b[i - 1] * inv_d[i - 1];
    d = a[i] - lo[i] * b[i - 1];
    for (int l = 0; l < 2; ++l) ok[l] = ok[l] && d[l] > tol[l];
    inv_d[i] = 1.0 / d;
    y[i] = rhs[i] - lo[i] * y[i - 1];
  }
  x[N - 1] = y[N - 1] * inv_d[N - 1];
  for (int i = N - 2; i >= 0; --i) x[i] = y[i] * inv_d[i] - lo[i + 1] * x[i + 1];
}

// A unit vector perpendicular to unit `n` (used only when the preferred edge is parallel
// to the normal, which a sane mesh never produces).
Vec3 AnyPerpendicular(const Vec3& n) {
  Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(a).normalized();
}

// The coefficients expressing the frame (tu, tv) (orthonormal, normal tn) in the frame
// (fu, fv) (orthonormal, normal fn) after rotating the former into the latter's plane by
// the smallest rotation taking tn to fn (Rusinkiewicz §3, "the coordinate systems must be
// rotated to be coplanar"). For x ⊥ tn that rotation is x - (x·fn)/(1 + tn·fn) (tn + fn).
// Output: rtu = u1 fu + v1 fv, rtv = u2 fu + v2 fv (in-plane components).
struct FrameMap {
  double u1, v1, u2, v2;
};

// MapFrame (below) for two corners of one vertex at once: tu, tv, tn are the vertex's (the
// same in both lanes), f the two faces' frames in lane 0 and 1; the same operations per lane as
// MapFrame's general case. Returns false when either lane is a fold (MapFrame's special case):
// the caller maps both corners one by one then.
struct FrameLanes {
  Lanes ux, uy, uz, vx, vy, vz, nx, ny, nz;  // tu, tv, tn, each coordinate in both lanes
};
struct FaceLanes {
  Lanes fu[3], fv[3], fn[3];
};
[[gnu::always_inline]] inline bool MapFrame2(const FrameLanes& t, const FaceLanes& f, Lanes& u1,
                                             Lanes& v1, Lanes& u2, Lanes& v2) {
  const Lanes d = Dot3(t.nx, t.ny, t.nz, f.fn[0], f.fn[1], f.fn[2]);
  if (!(d[0] > -1 + 1e-12) || !(d[1] > -1 + 1e-12)) return false;
  const Lanes q = 1.0 / (1.0 + d);
  const Lanes a = Dot3(t.ux, t.uy, t.uz, f.fn[0], f.fn[1], f.fn[2]) * q;
  const Lanes b = Dot3(t.vx, t.vy, t.vz, f.fn[0], f.fn[1], f.fn[2]) * q;
  const Lanes nu = Dot3(t.nx, t.ny, t.nz, f.fu[0], f.fu[1], f.fu[2]);
  const Lanes nv = Dot3(t.nx, t.ny, t.nz, f.fv[0], f.fv[1], f.fv[2]);
  u1 = Dot3(t.ux, t.uy, t.uz, f.fu[0], f.fu[1], f.fu[2]) - a * nu;
  v1 = Dot3(t.ux, t.uy, t.uz, f.fv[0], f.fv[1], f.fv[2]) - a * nv;
  u2 = Dot3(t.vx, t.vy, t.vz, f.fu[0], f.fu[1], f.fu[2]) - b * nu;
  v2 = Dot3(t.vx, t.vy, t.vz, f.fv[0], f.fv[1], f.fv[2]) - b * nv;
  return true;
}

// Expanded with s·fu = (tn·fu)/(1 + d) (fn ⊥ fu): nine dot products, no temporaries; this
// runs 3× per face in three passes and dominates the profile.
[[gnu::always_inline]] inline FrameMap MapFrame(const Vec3& tu, const Vec3& tv, const Vec3& tn,
                                                const Vec3& fu, const Vec3& fv, const Vec3& fn) {
  const double d = tn.dot(fn);
  if (!(d > -1 + 1e-12)) {
    // Opposite normals (a fold): any half turn about an in-plane axis will do; keep tu.
    return {tu.dot(fu), tu.dot(fv), -tv.dot(fu), -tv.dot(fv)};
  }
  const double q = 1 / (1 + d);
  const double a = tu.dot(fn) * q, b = tv.dot(fn) * q;
  const double nu = tn.dot(fu), nv = tn.dot(fv);
  return {tu.dot(fu) - a * nu, tu.dot(fv) - a * nv, tv.dot(fu) - b * nu, tv.dot(fv) - b * nv};
}

// Second fundamental form (ku, kuv, kv) given in the "from" frame, expressed in the frame
// whose vectors have coordinates m.(u1,v1), m.(u2,v2) there: II' = J II Jᵀ.
// T = double, or Lanes for two corners at once.
template <class T>
[[gnu::always_inline]] inline void MapTensor(T u1, T v1, T u2, T v2, T ku, T kuv, T kv, T& nu,
                                             T& nuv, T& nv) {
  nu = ku * u1 * u1 + 2.0 * kuv * u1 * v1 + kv * v1 * v1;
  nuv = ku * u1 * u2 + kuv * (u1 * v2 + v1 * u2) + kv * v1 * v2;
  nv = ku * u2 * u2 + 2.0 * kuv * u2 * v2 + kv * v2 * v2;
}
void MapTensor(const FrameMap& m, double ku, double kuv, double kv, double& nu, double& nuv,
               double& nv) {
  MapTensor<double>(m.u1, m.v1, m.u2, m.v2, ku, kuv, kv, nu, nuv, nv);
}

// The symmetric cubic form C (C_uuu, C_uuv, C_uvv, C_vvv) likewise: C'_ijk = C(e_i, e_j, e_k)
// with e_1 = (u1, v1), e_2 = (u2, v2) (Rusinkiewicz §4). T = double, or Lanes for two
// corners at once.
template <class T>
[[gnu::always_inline]] inline void MapCubic(T u1, T v1, T u2, T v2, T a, T b, T cc, T d,
                                            T (&out)[4]) {
  out[0] = a * u1 * u1 * u1 + 3.0 * b * u1 * u1 * v1 + 3.0 * cc * u1 * v1 * v1 + d * v1 * v1 * v1;
  out[1] = a * u1 * u1 * u2 + b * (u1 * u1 * v2 + 2.0 * u1 * v1 * u2) +
           cc * (v1 * v1 * u2 + 2.0 * u1 * v1 * v2) + d * v1 * v1 * v2;
  out[2] = a * u1 * u2 * u2 + b * (2.0 * u1 * u2 * v2 + v1 * u2 * u2) +
           cc * (u1 * v2 * v2 + 2.0 * v1 * u2 * v2) + d * v1 * v2 * v2;
  out[3] = a * u2 * u2 * u2 + 3.0 * b * u2 * u2 * v2 + 3.0 * cc * u2 * v2 * v2 + d * v2 * v2 * v2;
}

struct FaceFrame {
  Vec3 t, n, b;  // t along edge 0 (p2 - p1), n the unit face normal, b = n × t (stored: 5 uses)
};

// Two faces' frame axes side by side for the paired face fits (ForFacesInPairs): face `a` in
// lane 0, face `b` in lane 1.
[[gnu::always_inline]] inline void FrameAxesInLanes(const FaceFrame& a, const FaceFrame& b,
                                                    Lanes (&t)[3], Lanes (&bn)[3]) {
  for (int c = 0; c < 3; ++c) {
    t[c] = Lanes{a.t[c], b.t[c]};
    bn[c] = Lanes{a.b[c], b.b[c]};
  }
}

// Pivot threshold for the per-face fits, relative to the largest diagonal entry. The
// systems scale with edge length²; a triangle whose height is ~1e-5 of its longest edge
// reaches it (docs/curvature.md, "Degenerate input").
constexpr double kPivotTol = 1e-10;

// Boundary-normal fit: quadratic height field (5 unknowns); k-rings grow from the two-ring
// up to kMaxRings until at least kMinFitPoints neighbours. Measured: larger neighbourhoods
// or a cubic fit are worse on a cylinder rim (the height field over a tilted plane is not
// polynomial); fewer points leave corners in a single triangle 40% off on a saddle.
constexpr int kFit = 5;
constexpr std::size_t kMinFitPoints = 9;
constexpr int kMaxRings = 4;

// Output arrays (they live on after the stage, as ordinary std::vector blocks): no value
// initialisation where the type allows it, so pages are first touched by the worker threads,
// not by a serial memset (a first-touched 4 KiB page costs 2.7-22 µs on the benchmark VM).
// Those of 4 MiB or more also ask for transparent huge pages over their whole 2 MiB pages
// (core/huge_pages.h; the VM's THP mode is "madvise"). Advisory only. Measured in
// docs/benchmarks.md ("Curvature faults, session 13" and "session 14").
void AdviseLarge(void* p, std::size_t bytes) {
  if (bytes >= 2 * kHugePageBytes) AdviseHugePages(p, bytes);
}

// Output vectors: reserve, advise, then size (Eigen types: no initialisation; doubles are
// zeroed by resize, after the advice).
template <class T>
void Prepare(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  AdviseLarge(v.data(), n * sizeof(T));
  v.resize(n);
}

// ---- The stage as named steps over one set of scratch arrays. Each step is one parallel
// pass: per face (writes only that face's slots) or per vertex (gathers that vertex's
// corners in increasing face order).
//
// The scratch arrays (~98 MB on Spot ×2, 265 B per face) are the regions of one
// HugePageScratch (core/huge_page_scratch.h): two 2 MiB-aligned heap blocks of whole huge
// pages, advised before the steps first write them. Per-array advice after malloc covered only
// each array's whole huge pages, and the arrays' 4 KiB heads and tails were most of the stage's
// page faults (docs/benchmarks.md "Curvature faults, session 13" and "Curvature stage, session
// 14"). On free the advice is withdrawn except over the whole huge pages inside regions of 4 MiB
// or more (kKeepAdviceInside), which is what per-array advice left in the heap for the later
// stages. Every region is fully written by a parallel pass before it is read.
constexpr std::size_t kKeepAdviceInside = 2 * kHugePageBytes;
enum Region {
  kBoundary,
  kRing,
  kRingLen,
  kFrame,
  kCornerArea,
  kReferenced,
  kFten,
  kFaceOk,
  kVertexOk,
  kCmap,
  kCornerSlot,
  kFaceCOk,
  kSpare,
};

struct Work {
  const Mesh& mesh;
  const std::vector<Vec3>& P;
  const std::vector<Tri>& T;
  std::size_t nv, nf;
  VertexCorners vc;
  std::size_t ring_cap = 0;  // room for any vertex's one-ring in GatherOneRing
  HugePageScratch scratch;
  // One-rings, gathered once (FindBoundaryVertices) for the smoothing: vertex v's at
  // ring[2·vc.offset[v] ...] (room for 2 entries per corner), ring_len[v] of them.
  std::uint32_t* ring;
  std::uint32_t* ring_len;
  std::uint8_t *boundary, *referenced, *vertex_ok, *face_ok, *face_c_ok;
  FaceFrame* frame;
  std::array<double, 3>* corner_area;
  // Per-face tensor: II (first three entries) until the derivative step overwrites it with
  // the cubic C (which needs only the vertex tensors): one array instead of two.
  Eigen::Vector4d* ften;
  // Per corner: the vertex↔face frame map (AverageVertexCurvature), in vertex order (slot i
  // of vc.corner, so that both per-vertex passes stream it); corner_slot[3·f + k] is the
  // slot of corner k of face f (for the per-face pass; set for faces with a fit only).
  FrameMap* cmap;
  std::uint32_t* corner_slot;
  double* spare;  // the smoothing's second buffer (nv entries when it runs 2+ passes)

  Work(const Mesh& m, int smooth_iterations)
      : mesh(m),
        P(m.positions),
        T(m.triangles),
        nv(m.positions.size()),
        nf(m.triangles.size()),
        vc(BuildVertexCorners(m)),
        ring_cap(2 * static_cast<std::size_t>(vc.max_valence)),
        scratch({nv, 2 * std::size_t{vc.offset[nv]} * 4, nv * 4, nf * sizeof(FaceFrame),
                 nf * sizeof(std::array<double, 3>), nv, nf * sizeof(Eigen::Vector4d), nf, nv,
                 3 * nf * sizeof(FrameMap), 3 * nf * 4, nf,
                 smooth_iterations > 1 ? nv * sizeof(double) : 0},
                kKeepAdviceInside) {
    boundary = Take<std::uint8_t>(kBoundary, nv);
    ring = Take<std::uint32_t>(kRing, 2 * std::size_t{vc.offset[nv]});
    ring_len = Take<std::uint32_t>(kRingLen, nv);
    frame = Take<FaceFrame>(kFrame, nf);
    corner_area = Take<std::array<double, 3>>(kCornerArea, nf);
    referenced = Take<std::uint8_t>(kReferenced, nv);
    ften = Take<Eigen::Vector4d>(kFten, nf);
    face_ok = Take<std::uint8_t>(kFaceOk, nf);
    vertex_ok = Take<std::uint8_t>(kVertexOk, nv);
    cmap = Take<FrameMap>(kCmap, 3 * nf);
    corner_slot = Take<std::uint32_t>(kCornerSlot, 3 * nf);
    face_c_ok = Take<std::uint8_t>(kFaceCOk, nf);
    spare = smooth_iterations > 1 ? Take<double>(kSpare, nv) : nullptr;
  }
  template <class T>
  T* Take(Region r, std::size_t n) {
    T* p = scratch.region_as<T>(r);
    std::uninitialized_default_construct_n(p, n);  // trivial types: no writes
    return p;
  }
  std::uint32_t Face(std::uint32_t i) const { return vc.corner[i] / 3; }
  std::uint32_t Corner(std::uint32_t i) const { return vc.corner[i] % 3; }
};

// Boundary flags: a vertex with a neighbour across an edge of a single triangle; and the
// one-rings, kept for the smoothing.
void FindBoundaryVertices(Work& w) {
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
    bool b = false;
    w.ring_len[vi] = GatherOneRing(w.vc, w.T, vi, w.ring + 2 * std::size_t{w.vc.offset[vi]}, &b);
    w.boundary[vi] = b;
  }
}

// Corner areas of one triangle with edges e[j] (from corner j+1 to j+2) and area `area` > 0.
// Both rules give the Voronoi split (|PR|² cot Q + |PQ|² cot R) / 8 in a non-obtuse triangle
// and sum to the area; docs/curvature.md "Areas".
std::array<double, 3> SplitArea(const Vec3 (&e)[3], double area, CornerAreas rule) {
  double l2[3];  // length² of the edge opposite corner k
  for (int k = 0; k < 3; ++k) l2[k] = e[k].squaredNorm();
  std::array<double, 3> ca{};
  if (rule == CornerAreas::kTrimesh2) {
    // trimesh2 (TriMesh_pointareas.cc): w_k = l2[k] (l2[k+1] + l2[k+2] − l2[k]) is
    // 8·area·l2[k]·cot(angle k), so w_k <= 0 exactly when corner k is obtuse (or right).
    // Then each other corner j gets the right triangle cut off by the perpendicular bisector
    // of its edge to k: |e_jk|² tan(angle j) / 8 = −l2[edge jk] area / (4 e_k·e_(edge jk));
    // corner k gets the rest. Otherwise the Voronoi split from the w's.
    double w[3];
    for (int k = 0; k < 3; ++k) w[k] = l2[k] * (l2[(k + 1) % 3] + l2[(k + 2) % 3] - l2[k]);
    for (int k = 0; k < 3; ++k) {
      if (w[k] > 0) continue;
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      // Corner a's edge to k is e[b] (opposite b); corner b's edge to k is e[a].
      ca[a] = -0.25 * l2[b] * area / e[k].dot(e[b]);
      ca[b] = -0.25 * l2[a] * area / e[k].dot(e[a]);
      ca[k] = area - ca[a] - ca[b];
      return ca;
    }
    const double s = 0.5 * area / (w[0] + w[1] + w[2]);
    for (int k = 0; k < 3; ++k) ca[k] = s * (w[(k + 1) % 3] + w[(k + 2) % 3]);
    return ca;
  }
  // Meyer et al. 2003 §3.3, Fig. 4 ("mixed" area). dot[k]: the dot product of the edges
  // leaving corner k (2 area · cot of the angle at k).
  double dot[3];
  for (int k = 0; k < 3; ++k) dot[k] = -e[(k + 1) % 3].dot(e[(k + 2) % 3]);
  int obtuse = -1;
  for (int k = 0; k < 3; ++k)
    if (dot[k] < 0) obtuse = k;
  if (obtuse >= 0) {
    for (int k = 0; k < 3; ++k) ca[k] = (k == obtuse ? 0.5 : 0.25) * area;
    return ca;
  }
  const double s = 1.0 / (8 * 2 * area);  // cot(angle at k) = dot[k] / (2 area)
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    ca[k] = s * (l2[k2] * dot[k2] + l2[k1] * dot[k1]);  // edge k–k1 is opposite k2
  }
  return ca;
}

// Per face: the frame (t along edge 0, unit normal) and the corner areas. Zero-area faces get
// a zero frame and zero areas.
void FaceFramesAndCornerAreas(Work& w, CornerAreas rule) {
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index fi = 0; fi < static_cast<Index>(w.nf); ++fi) {
    const Tri& t = w.T[fi];
    const Vec3 e[3] = {w.P[t[2]] - w.P[t[1]], w.P[t[0]] - w.P[t[2]], w.P[t[1]] - w.P[t[0]]};
    const Vec3 c = e[0].cross(e[1]);
    const double c_norm = c.norm();
    FaceFrame& fr = w.frame[fi];
    const double e0n = e[0].norm();
    if (c_norm > 0 && e0n > 0 && std::isfinite(c_norm)) {
      fr.t = e[0] / e0n;
      fr.n = c / c_norm;
      fr.b = fr.n.cross(fr.t);
    } else {
      fr.t = fr.n = fr.b = Vec3::Zero();
    }
    const double area = 0.5 * c_norm;
    auto& ca = w.corner_area[fi];
    ca = {0, 0, 0};
    if (!(area > 0) || !std::isfinite(area)) continue;
    ca = SplitArea(e, area, rule);
  }
}

// Per vertex: normal and area (the sum of its corner areas).
// Normals (when the mesh has none): Max 1999 weights, as trimesh2: each face adds
// (a × b) / (|a|² |b|²) for the two edges a, b leaving the vertex, which is exact for
// vertices on a sphere. Fallback when that sum vanishes: area weights (plain a × b).
void VertexNormalsAndAreas(Work& w, CurvatureField& out) {
  Prepare(out.normal, w.nv);  // Eigen vectors: no initialisation, written below
  Prepare(out.area, w.nv);
  const bool from_mesh = out.report.normals_from_mesh = w.mesh.has_normals();
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
    const std::uint32_t b = w.vc.begin(vi), e = w.vc.end(vi);
    out.normal[vi].setZero();
    out.area[vi] = 0;
    w.referenced[vi] = 0;
    if (b == e) continue;
    double area = 0;
    for (std::uint32_t i = b; i < e; ++i) area += w.corner_area[w.Face(i)][w.Corner(i)];
    out.area[vi] = area;
    Vec3 nmax = Vec3::Zero(), narea = Vec3::Zero();
    // Two corners at a time in Lanes (edges, cross product, |a|² |c|², x / l: the operations
    // of Eigen's cross, squaredNorm and quotient per lane); the sums add them in order.
    auto computed = [&] {
      const Vec3& o = w.P[vi];
      auto edges = [&](std::uint32_t i, int j) -> const Vec3& {
        return w.P[w.T[w.Face(i)][(w.Corner(i) + j) % 3]];
      };
      auto add = [&](const double(&x)[3], double l, const double(&q)[3]) {
        narea += Vec3(x[0], x[1], x[2]);
        if (l > 0) nmax += Vec3(q[0], q[1], q[2]);
      };
      std::uint32_t i = b;
      for (; i + 1 < e; i += 2) {
        const Vec3 &a0 = edges(i, 1), &c0 = edges(i, 2), &a1 = edges(i + 1, 1),
                   &c1 = edges(i + 1, 2);
        Lanes a[3], c[3];
        for (int j = 0; j < 3; ++j) {
          a[j] = Lanes{a0[j], a1[j]} - o[j];
          c[j] = Lanes{c0[j], c1[j]} - o[j];
        }
        const Lanes x[3] = {a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2],
                            a[0] * c[1] - a[1] * c[0]};
        const Lanes l =
            Dot3(a[0], a[1], a[2], a[0], a[1], a[2]) * Dot3(c[0], c[1], c[2], c[0], c[1], c[2]);
        const Lanes q[3] = {x[0] / l, x[1] / l, x[2] / l};
        for (int lane = 0; lane < 2; ++lane)
          add({x[0][lane], x[1][lane], x[2][lane]}, l[lane], {q[0][lane], q[1][lane], q[2][lane]});
      }
      if (i < e) {
        const Vec3 a = edges(i, 1) - o, c = edges(i, 2) - o;
        const Vec3 x = a.cross(c);
        const double l = a.squaredNorm() * c.squaredNorm();
        narea += x;
        if (l > 0) nmax += x / l;
      }
    };
    Vec3 n = Vec3::Zero();
    if (from_mesh) n = w.mesh.normals[vi];
    double len = n.norm();
    if (!(len > 0) || !std::isfinite(len)) {
      computed();  // no (usable) file normal
      n = nmax;
      len = n.norm();
    }
    if (!(len > 0) || !std::isfinite(len)) {
      n = narea;
      len = n.norm();
    }
    if (!(len > 0) || !std::isfinite(len)) continue;  // no usable normal: stays all zeros
    n /= len;
    out.normal[vi] = n;
    w.referenced[vi] = 1;
  }
}

// Boundary normals (computed normals only). A one-sided fan makes the Max normal O(h) wrong,
// and since the fit below divides normal differences by edge lengths, that is an O(1)
// curvature error at the boundary and in the next row (measured: K off by 50% and 25% on a
// saddle patch). Instead: least-squares height field z = d x + e y + a x² + b xy + c y²
// through the vertex over its two-ring (or more), in the tangent frame of the Max normal;
// the fitted gradient gives the normal with O(h²) error (docs/curvature.md).
void FitBoundaryNormals(const Work& w, CurvatureField& out) {
  if (out.report.normals_from_mesh) return;
#pragma omp parallel
  {
    std::vector<std::uint32_t> two, buf(w.ring_cap);  // per thread, rebuilt per vertex
#pragma omp for schedule(dynamic, kChunk)
    for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
      if (!w.boundary[vi] || !w.referenced[vi]) continue;
      // Grow k-rings from the vertex: at least the two-ring, more (up to the four-ring)
      // until enough points, so that corners in a single triangle still get a sound fit.
      two.assign(1, static_cast<std::uint32_t>(vi));
      for (int k = 0; k < kMaxRings && (k < 2 || two.size() < kMinFitPoints + 1); ++k) {
        const std::size_t end = two.size();
        for (std::size_t i = 0; i < end; ++i) {
          const std::uint32_t len = GatherOneRing(w.vc, w.T, two[i], buf.data());
          two.insert(two.end(), buf.data(), buf.data() + len);
        }
        std::sort(two.begin(), two.end());
        two.erase(std::unique(two.begin(), two.end()), two.end());
      }
      const Vec3 n0 = out.normal[vi];
      const Vec3 u = AnyPerpendicular(n0), v = n0.cross(u);
      double h = 0;
      for (std::uint32_t q : two) h = std::max(h, (w.P[q] - w.P[vi]).norm());
      if (!(h > 0) || two.size() < kMinFitPoints + 1) continue;  // keep the Max normal
      double A[kFit][kFit] = {}, m[kFit] = {}, x[kFit];
      for (std::uint32_t q : two) {
        if (q == static_cast<std::uint32_t>(vi)) continue;
        const Vec3 d = (w.P[q] - w.P[vi]) / h;
        const double px = d.dot(u), py = d.dot(v), pz = d.dot(n0);
        const double row[kFit] = {px, py, px * px, px * py, py * py};
        for (int a = 0; a < kFit; ++a) {
          for (int c = a; c < kFit; ++c) A[a][c] += row[a] * row[c];
          m[a] += row[a] * pz;
        }
      }
      if (!SolveSpd<kFit>(A, m, x, 1e-12)) continue;
      Vec3 n = n0 - x[0] * u - x[1] * v;
      const double len = n.norm();
      if (!(len > 0) || !std::isfinite(len)) continue;
      n /= len;
      if (n.dot(n0) < 0.5) continue;  // implausible fit (sheet folds over): keep Max
      out.normal[vi] = n;
    }
  }
}

// Calls two(a, b) on the faces f with fit(f) two at a time (a < b) and one(f) on a face left
// without a partner (at most one per thread), over a dynamic schedule: each face is fitted
// exactly once, and which faces share a call decides nothing (each writes only its own slots).
template <class Fit, class One, class Two>
void ForFacesInPairs(std::size_t nf, const Fit& fit, const One& one, const Two& two) {
#pragma omp parallel
  {
    constexpr std::size_t kNone = ~std::size_t{0};
    std::size_t held = kNone;  // a face to fit, waiting for a second one (this thread's)
#pragma omp for schedule(dynamic, kChunk) nowait
    for (Index fi = 0; fi < static_cast<Index>(nf); ++fi) {
      const auto f = static_cast<std::size_t>(fi);
      if (!fit(f)) continue;
      if (held == kNone) {
        held = f;
        continue;
      }
      two(held, f);
      held = kNone;
    }
    if (held != kNone) one(held);
  }
}

// Per face: least-squares second fundamental form from the normal differences along the
// three edges (Rusinkiewicz §3, eq. 4): II · (e·t, e·b) = (Δn·t, Δn·b) for each edge e from
// corner next(j) to prev(j) with Δn = n_prev − n_next; unknowns (e, f, g) of II = [e f; f g].
// With outward normals Δn points along e on a sphere, hence k > 0 where convex
// (interfaces.md). The 3×3 normal equations are solved in full (all entries set).
//
// Faces that pass the tests run two at a time in Lanes, as in FitFaceDerivatives.
template <class T>
[[gnu::always_inline]] inline void CurvatureSystem(const T (&ft)[3], const T (&fb)[3],
                                                   const T (&p)[3][3], const T (&nr)[3][3],
                                                   T (&diag)[3], T (&off)[2], T (&m)[3]) {
  T a00 = T{} + 0.0, a01 = a00, a22 = a00;
  m[0] = m[1] = m[2] = a00;
  for (int j = 0; j < 3; ++j) {
    const int nx = (j + 1) % 3, pv = (j + 2) % 3;
    const T e0 = p[pv][0] - p[nx][0], e1 = p[pv][1] - p[nx][1], e2 = p[pv][2] - p[nx][2];
    const T n0 = nr[pv][0] - nr[nx][0], n1 = nr[pv][1] - nr[nx][1], n2 = nr[pv][2] - nr[nx][2];
    const T u = Dot3(e0, e1, e2, ft[0], ft[1], ft[2]), v = Dot3(e0, e1, e2, fb[0], fb[1], fb[2]);
    const T dnu = Dot3(n0, n1, n2, ft[0], ft[1], ft[2]);
    const T dnv = Dot3(n0, n1, n2, fb[0], fb[1], fb[2]);
    a00 += u * u;
    a01 += u * v;
    a22 += v * v;
    m[0] += dnu * u;
    m[1] += dnu * v + dnv * u;
    m[2] += dnv * v;
  }
  // A = [w00 w01 0; w01 w00+w22 w01; 0 w01 w22]: tridiagonal.
  diag[0] = a00;
  diag[1] = a00 + a22;
  diag[2] = a22;
  off[0] = a01;
  off[1] = a01;
}

void FitFaceCurvature(Work& w, const CurvatureField& out) {
  auto store = [&](std::size_t f, double x0, double x1, double x2) {
    if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(x2)) return;
    w.ften[f] = {x0, x1, x2, 0};
    w.face_ok[f] = 1;
  };
  auto one = [&](std::size_t fi) {
    const Tri& t = w.T[fi];
    const FaceFrame& fr = w.frame[fi];
    double ft[3], fb[3], p[3][3], nr[3][3];
    for (int c = 0; c < 3; ++c) {
      ft[c] = fr.t[c];
      fb[c] = fr.b[c];
    }
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        p[k][c] = w.P[t[k]][c];
        nr[k][c] = out.normal[t[k]][c];
      }
    double diag[3], off[2], m[3], x[3];
    CurvatureSystem<double>(ft, fb, p, nr, diag, off, m);
    if (!SolveTridiagonalSpd<3>(diag, off, m, x, kPivotTol)) return;
    store(fi, x[0], x[1], x[2]);
  };
  auto two = [&](std::size_t fa, std::size_t fb_) {
    const Tri &ta = w.T[fa], &tb = w.T[fb_];
    const FaceFrame &ra = w.frame[fa], &rb = w.frame[fb_];
    Lanes ft[3], fb[3], p[3][3], nr[3][3];
    FrameAxesInLanes(ra, rb, ft, fb);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        p[k][c] = Lanes{w.P[ta[k]][c], w.P[tb[k]][c]};
        nr[k][c] = Lanes{out.normal[ta[k]][c], out.normal[tb[k]][c]};
      }
    Lanes diag[3], off[2], m[3], x[3];
    CurvatureSystem<Lanes>(ft, fb, p, nr, diag, off, m);
    bool ok[2];
    SolveTridiagonalSpd2<3>(diag, off, m, x, kPivotTol, ok);
    if (ok[0]) store(fa, x[0][0], x[1][0], x[2][0]);
    if (ok[1]) store(fb_, x[0][1], x[1][1], x[2][1]);
  };
  auto fit = [&](std::size_t fi) {
    const Tri& t = w.T[fi];
    w.ften[fi].setZero();
    w.face_ok[fi] = 0;
    return !w.frame[fi].n.isZero(0) && w.referenced[t[0]] && w.referenced[t[1]] &&
           w.referenced[t[2]];
  };
  ForFacesInPairs(w.nf, fit, one, two);
}

// Per vertex: rotate each face's tensor into the vertex frame, average with the corner area
// as weight (Rusinkiewicz §3, "per-vertex curvature"), then diagonalize: k1, k2 with
// |k1| >= |k2|, d2 = n × d1 (interfaces.md).
// Per corner it also stores the frame map between its vertex and the face, reused by both
// derivative steps. It first relates the initial vertex frame (u, v) to the face frame and
// is then turned into the principal frame (d1, d2) by the in-plane rotation from the
// diagonalisation: rows = R d1, R d2 in face coordinates (t, b), R the rotation taking the
// vertex normal to the face normal. (R maps n × d1 to n_f × R d1, so rotating the rows is
// exact.) Only corners of faces with a fit are written or read.
void AverageVertexCurvature(Work& w, CurvatureField& out) {
  Prepare(out.k1, w.nv);
  Prepare(out.k2, w.nv);
  Prepare(out.d1, w.nv);
  Prepare(out.d2, w.nv);
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
    out.k1[vi] = out.k2[vi] = 0;
    out.d1[vi].setZero();
    out.d2[vi].setZero();
    w.vertex_ok[vi] = 0;
    if (!w.referenced[vi]) continue;
    const Vec3& n = out.normal[vi];
    // Initial tangent frame from the first face's edge leaving the vertex (any tangent
    // works; the choice only has to be deterministic).
    Vec3 u;
    {
      const std::uint32_t f = w.Face(w.vc.begin(vi)), k = w.Corner(w.vc.begin(vi));
      u = (w.P[w.T[f][(k + 1) % 3]] - w.P[vi]).cross(n);
      const double ul = u.norm();
      u = ul > 0 ? Vec3(u / ul) : AnyPerpendicular(n);
    }
    const Vec3 v = n.cross(u);
    double su = 0, suv = 0, sv = 0, wsum = 0;
    auto add = [&](double wt, double a, double b, double c) {
      su += wt * a;
      suv += wt * b;
      sv += wt * c;
      wsum += wt;
    };
    // One corner alone (MapFrame, MapTensor).
    auto one = [&](std::uint32_t i) {
      const std::uint32_t f = w.Face(i), k = w.Corner(i);
      const FaceFrame& fr = w.frame[f];
      const FrameMap map = MapFrame(u, v, n, fr.t, fr.b, fr.n);
      w.cmap[i] = map;
      w.corner_slot[w.vc.corner[i]] = i;
      double a, b, c;
      MapTensor(map, w.ften[f][0], w.ften[f][1], w.ften[f][2], a, b, c);
      add(w.corner_area[f][k], a, b, c);
    };
    // Corners with a fit two at a time (lane 0 the earlier; MapFrame2, MapTensor on Lanes);
    // the sums add them in order.
    auto L = [](double x) { return Lanes{x, x}; };
    const FrameLanes tl = {L(u.x()), L(u.y()), L(u.z()), L(v.x()), L(v.y()),
                           L(v.z()), L(n.x()), L(n.y()), L(n.z())};
    constexpr std::uint32_t kNone = ~std::uint32_t{0};
    std::uint32_t held = kNone;  // a corner with a fit waiting for a second one
    for (std::uint32_t i = w.vc.begin(vi); i < w.vc.end(vi); ++i) {
      if (!w.face_ok[w.Face(i)]) continue;
      if (held == kNone) {
        held = i;
        continue;
      }
      const std::uint32_t fp = w.Face(held), fq = w.Face(i);
      const FaceFrame &p = w.frame[fp], &q = w.frame[fq];
      FaceLanes fl;
      for (int c = 0; c < 3; ++c) {
        fl.fu[c] = Lanes{p.t[c], q.t[c]};
        fl.fv[c] = Lanes{p.b[c], q.b[c]};
        fl.fn[c] = Lanes{p.n[c], q.n[c]};
      }
      Lanes u1, v1, u2, v2;
      if (!MapFrame2(tl, fl, u1, v1, u2, v2)) {
        one(held);
        one(i);
        held = kNone;
        continue;
      }
      w.cmap[held] = {u1[0], v1[0], u2[0], v2[0]};
      w.cmap[i] = {u1[1], v1[1], u2[1], v2[1]};
      w.corner_slot[w.vc.corner[held]] = held;
      w.corner_slot[w.vc.corner[i]] = i;
      const Eigen::Vector4d &tp = w.ften[fp], &tq = w.ften[fq];
      Lanes a, b, c;
      MapTensor<Lanes>(u1, v1, u2, v2, Lanes{tp[0], tq[0]}, Lanes{tp[1], tq[1]},
                       Lanes{tp[2], tq[2]}, a, b, c);
      add(w.corner_area[fp][w.Corner(held)], a[0], b[0], c[0]);
      add(w.corner_area[fq][w.Corner(i)], a[1], b[1], c[1]);
      held = kNone;
    }
    if (held != kNone) one(held);
    if (!(wsum > 0)) {
      // Every face skipped: no curvature evidence; k = 0 with the initial frame.
      out.d1[vi] = u;
      out.d2[vi] = n.cross(u);
      continue;
    }
    su /= wsum;
    suv /= wsum;
    sv /= wsum;
    // Jacobi rotation of the symmetric 2×2 [su suv; suv sv].
    double cs = 1, sn = 0, tt = 0;
    if (suv != 0) {
      const double h = 0.5 * (sv - su) / suv;
      tt = (h < 0 ? -1.0 : 1.0) / (std::abs(h) + std::sqrt(1 + h * h));
      cs = 1 / std::sqrt(1 + tt * tt);
      sn = tt * cs;
    }
    double k1 = su - tt * suv, k2 = sv + tt * suv;
    double al = cs, be = -sn;  // d1 = al u + be v, hence d2 = n × d1 = -be u + al v
    if (std::abs(k1) < std::abs(k2)) {
      std::swap(k1, k2);
      al = sn;
      be = cs;
    }
    const Vec3 d1 = al * u + be * v;
    out.k1[vi] = k1;
    out.k2[vi] = k2;
    out.d1[vi] = d1;
    out.d2[vi] = n.cross(d1);
    w.vertex_ok[vi] = 1;
    for (std::uint32_t i = w.vc.begin(vi); i < w.vc.end(vi); ++i) {
      if (!w.face_ok[w.Face(i)]) continue;
      FrameMap& m = w.cmap[i];
      const FrameMap o = m;
      m = {al * o.u1 + be * o.u2, al * o.v1 + be * o.v2, -be * o.u1 + al * o.u2,
           -be * o.v1 + al * o.v2};
    }
  }
}

// Per face: the curvature derivative, one order up (Rusinkiewicz §4): the vertex tensors,
// rotated into the face frame, differ along each edge by dII(e); fit the cubic
// C = (a, b, c, d) with dII(u, v) = [a u + b v, b u + c v; b u + c v, c u + d v]. The
// off-diagonal equation is weighted 2 (it appears twice in the tensor: Frobenius norm of the
// residual), giving the 4×4 normal equations below.
//
// Faces that pass the tests run two at a time in Lanes (DerivativeSystem and the Thomas solve
// with the same operations per lane as on doubles); a lane whose pivot test fails is dropped,
// as the one-face solve would have returned.
template <class T>
[[gnu::always_inline]] inline void DerivativeSystem(const T (&ft)[3], const T (&fb)[3],
                                                    const T (&p)[3][3], const T (&vt)[3][3],
                                                    T (&diag)[4], T (&off)[3], T (&m)[4]) {
  T a00 = T{} + 0.0, a01 = a00, a33 = a00;
  m[0] = m[1] = m[2] = m[3] = a00;
  for (int j = 0; j < 3; ++j) {
    const int nx = (j + 1) % 3, pv = (j + 2) % 3;
    const T e0 = p[pv][0] - p[nx][0], e1 = p[pv][1] - p[nx][1], e2 = p[pv][2] - p[nx][2];
    const T u = Dot3(e0, e1, e2, ft[0], ft[1], ft[2]), v = Dot3(e0, e1, e2, fb[0], fb[1], fb[2]);
    const T dk0 = vt[pv][0] - vt[nx][0], dk1 = vt[pv][1] - vt[nx][1], dk2 = vt[pv][2] - vt[nx][2];
    a00 += u * u;
    a01 += u * v;
    a33 += v * v;
    m[0] += u * dk0;
    m[1] += v * dk0 + 2.0 * u * dk1;
    m[2] += 2.0 * v * dk1 + u * dk2;
    m[3] += v * dk2;
  }
  // A = [w00 w01 0 0; w01 2w00+w33 2w01 0; 0 2w01 w00+2w33 w01; 0 0 w01 w33].
  diag[0] = a00;
  diag[1] = 2.0 * a00 + a33;
  diag[2] = a00 + 2.0 * a33;
  diag[3] = a33;
  off[0] = a01;
  off[1] = 2.0 * a01;
  off[2] = a01;
}

void FitFaceDerivatives(Work& w, const CurvatureField& out) {
  // Writes the cubic of face f from its solution x, unless x has a non-finite entry.
  auto store = [&](std::size_t f, double x0, double x1, double x2, double x3) {
    if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(x2) || !std::isfinite(x3))
      return;
    w.ften[f] = {x0, x1, x2, x3};
    w.face_c_ok[f] = 1;
  };
  // The vertex tensor k1 d1⊗d1 + k2 d2⊗d2 of corner k seen from face f: the transpose of the
  // corner's map (face frame rotated into the vertex plane, in (d1, d2) coordinates).
  auto corner_map = [&](std::size_t f, int k) -> const FrameMap& {
    return w.cmap[w.corner_slot[3 * f + k]];
  };
  auto one = [&](std::size_t fi) {
    const Tri& t = w.T[fi];
    const FaceFrame& fr = w.frame[fi];
    double ft[3], fb[3], p[3][3], vt[3][3];
    for (int c = 0; c < 3; ++c) {
      ft[c] = fr.t[c];
      fb[c] = fr.b[c];
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k];
      for (int c = 0; c < 3; ++c) p[k][c] = w.P[v][c];
      const FrameMap& c = corner_map(fi, k);
      MapTensor<double>(c.u1, c.u2, c.v1, c.v2, out.k1[v], 0, out.k2[v], vt[k][0], vt[k][1],
                        vt[k][2]);
    }
    double diag[4], off[3], m[4], x[4];
    DerivativeSystem<double>(ft, fb, p, vt, diag, off, m);
    if (!SolveTridiagonalSpd<4>(diag, off, m, x, kPivotTol)) return;
    store(fi, x[0], x[1], x[2], x[3]);
  };
  auto two = [&](std::size_t fa, std::size_t fb_) {
    const Tri &ta = w.T[fa], &tb = w.T[fb_];
    const FaceFrame &ra = w.frame[fa], &rb = w.frame[fb_];
    Lanes ft[3], fb[3], p[3][3], vt[3][3];
    FrameAxesInLanes(ra, rb, ft, fb);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t va = ta[k], vb = tb[k];
      for (int c = 0; c < 3; ++c) p[k][c] = Lanes{w.P[va][c], w.P[vb][c]};
      const FrameMap &ca = corner_map(fa, k), &cb = corner_map(fb_, k);
      MapTensor<Lanes>(Lanes{ca.u1, cb.u1}, Lanes{ca.u2, cb.u2}, Lanes{ca.v1, cb.v1},
                       Lanes{ca.v2, cb.v2}, Lanes{out.k1[va], out.k1[vb]}, Lanes{0, 0},
                       Lanes{out.k2[va], out.k2[vb]}, vt[k][0], vt[k][1], vt[k][2]);
    }
    Lanes diag[4], off[3], m[4], x[4];
    DerivativeSystem<Lanes>(ft, fb, p, vt, diag, off, m);
    bool ok[2];
    SolveTridiagonalSpd2<4>(diag, off, m, x, kPivotTol, ok);
    if (ok[0]) store(fa, x[0][0], x[1][0], x[2][0], x[3][0]);
    if (ok[1]) store(fb_, x[0][1], x[1][1], x[2][1], x[3][1]);
  };
  auto fit = [&](std::size_t fi) {
    const Tri& t = w.T[fi];
    w.face_c_ok[fi] = 0;
    return w.face_ok[fi] && w.vertex_ok[t[0]] && w.vertex_ok[t[1]] && w.vertex_ok[t[2]];
  };
  ForFacesInPairs(w.nf, fit, one, two);
}

// Per vertex: each face's cubic into the (d1, d2) frame, corner-area-weighted average. The
// corners with a fit are mapped two at a time (Lanes); the sums still add them one by one in
// corner order.
void AverageVertexDerivatives(const Work& w, CurvatureField& out) {
  Prepare(out.dcurv, w.nv);
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
    out.dcurv[vi].setZero();
    if (!w.vertex_ok[vi]) continue;
    double s[4] = {0, 0, 0, 0};
    double wsum = 0;
    auto add = [&](double wt, const double(&c)[4]) {
      for (int j = 0; j < 4; ++j) s[j] += wt * c[j];
      wsum += wt;
    };
    constexpr std::uint32_t kNone = ~std::uint32_t{0};
    std::uint32_t held = kNone;  // a corner with a fit waiting for a second one
    for (std::uint32_t i = w.vc.begin(vi); i < w.vc.end(vi); ++i) {
      if (!w.face_c_ok[w.Face(i)]) continue;
      if (held == kNone) {
        held = i;
        continue;
      }
      const FrameMap &p = w.cmap[held], &q = w.cmap[i];
      const Eigen::Vector4d &cp = w.ften[w.Face(held)], &cq = w.ften[w.Face(i)];
      Lanes c[4];
      MapCubic<Lanes>(Lanes{p.u1, q.u1}, Lanes{p.v1, q.v1}, Lanes{p.u2, q.u2}, Lanes{p.v2, q.v2},
                      Lanes{cp[0], cq[0]}, Lanes{cp[1], cq[1]}, Lanes{cp[2], cq[2]},
                      Lanes{cp[3], cq[3]}, c);
      const Lanes wt = {w.corner_area[w.Face(held)][w.Corner(held)],
                        w.corner_area[w.Face(i)][w.Corner(i)]};
      add(wt[0], {c[0][0], c[1][0], c[2][0], c[3][0]});
      add(wt[1], {c[0][1], c[1][1], c[2][1], c[3][1]});
      held = kNone;
    }
    if (held != kNone) {
      const FrameMap& p = w.cmap[held];
      const Eigen::Vector4d& cp = w.ften[w.Face(held)];
      double c[4];
      MapCubic<double>(p.u1, p.v1, p.u2, p.v2, cp[0], cp[1], cp[2], cp[3], c);
      add(w.corner_area[w.Face(held)][w.Corner(held)], c);
    }
    if (wsum > 0) out.dcurv[vi] = Eigen::Vector4d(s[0], s[1], s[2], s[3]) / wsum;
  }
}

// K and its smoothing (thesis §3.4, Fig. 4.18): K_smooth(v) = Σ A_u K_u / Σ A_u over u in
// {v} ∪ one-ring(v), `iterations` times (Jacobi style: each pass reads the previous only).
void SmoothGaussianCurvature(const Work& w, int iterations, CurvatureField& out) {
  Prepare(out.K, w.nv);
#pragma omp parallel for schedule(dynamic, kChunk)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) out.K[vi] = out.k1[vi] * out.k2[vi];
  Prepare(out.K_smooth, w.nv);
  if (iterations == 0) {
    std::copy(out.K.begin(), out.K.end(), out.K_smooth.begin());
    return;
  }
  // Pass `it` reads the previous pass's values (the first reads K itself) and writes K_smooth
  // or a scratch array, chosen so that the last pass writes K_smooth: no copy of K, no
  // second output-sized vector.
  const double* src = out.K.data();
  for (int it = 0; it < iterations; ++it) {
    double* const dst = (iterations - 1 - it) % 2 == 0 ? out.K_smooth.data() : w.spare;
#pragma omp parallel for schedule(dynamic, kChunk)
    for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
      double s = out.area[vi] * src[vi], sw = out.area[vi];
      const std::uint32_t* ring = w.ring + 2 * std::size_t{w.vc.offset[vi]};
      for (std::uint32_t i = 0; i < w.ring_len[vi]; ++i) {
        s += out.area[ring[i]] * src[ring[i]];
        sw += out.area[ring[i]];
      }
      dst[vi] = sw > 0 ? s / sw : src[vi];
    }
    src = dst;
  }
}

// Guarantee: nothing non-finite leaves the stage. The steps above are written not to
// produce NaN/inf; this catches what slips through (counted, should stay 0), and fills the
// report. (Integer counts: the OpenMP reduction is exact, hence deterministic.)
void SanitizeAndReport(const Work& w, CurvatureField& out) {
  std::size_t sanitized = 0, unref = 0, nbound = 0, no_fit = 0;
#pragma omp parallel for schedule(dynamic, kChunk) reduction(+ : sanitized, unref, nbound, no_fit)
  for (Index vi = 0; vi < static_cast<Index>(w.nv); ++vi) {
    const auto v = static_cast<std::size_t>(vi);
    auto fix = [&](double& x) {
      if (!std::isfinite(x)) {
        x = 0;
        ++sanitized;
      }
    };
    fix(out.k1[v]);
    fix(out.k2[v]);
    fix(out.K[v]);
    fix(out.K_smooth[v]);
    fix(out.area[v]);
    for (int i = 0; i < 4; ++i) fix(out.dcurv[v][i]);
    for (int i = 0; i < 3; ++i) {
      fix(out.normal[v][i]);
      fix(out.d1[v][i]);
      fix(out.d2[v][i]);
    }
    if (w.vc.begin(v) == w.vc.end(v)) ++unref;
    if (w.boundary[v]) ++nbound;
    if (w.referenced[v] && !w.vertex_ok[v]) ++no_fit;
  }
  std::size_t skipped = 0;
  for (std::size_t f = 0; f < w.nf; ++f) skipped += w.face_ok[f] ? 0 : 1;
  auto& R = out.report;
  R.unreferenced_vertices = unref;
  R.boundary_vertices = nbound;
  R.faces_skipped = skipped;
  R.vertices_without_fit = no_fit;
  R.values_sanitized = sanitized;
}

}  // namespace

const char* CornerAreasName(CornerAreas a) {
  return a == CornerAreas::kMeyer ? "meyer" : "trimesh2";
}

bool ParseCornerAreas(const std::string& text, CornerAreas& out) {
  if (text == "trimesh2") {
    out = CornerAreas::kTrimesh2;
    return true;
  }
  if (text == "meyer") {
    out = CornerAreas::kMeyer;
    return true;
  }
  return false;
}

CurvatureField ComputeCurvature(const Mesh& mesh, const CurvatureOptions& options) {
  CurvatureField out;
  Work w(mesh, options.smooth_iterations);
  FindBoundaryVertices(w);
  FaceFramesAndCornerAreas(w, options.areas);
  VertexNormalsAndAreas(w, out);
  FitBoundaryNormals(w, out);
  FitFaceCurvature(w, out);
  AverageVertexCurvature(w, out);
  FitFaceDerivatives(w, out);
  AverageVertexDerivatives(w, out);
  SmoothGaussianCurvature(w, options.smooth_iterations, out);
  SanitizeAndReport(w, out);
  return out;
}

}  // namespace st
