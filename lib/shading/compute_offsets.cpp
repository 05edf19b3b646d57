// Local shading edits: thesis §4.3 (Eq. 4.3, Figs. 4.14–4.16), after Todo et al. 2007.
// See compute_offsets.h for the steps; docs/shading.md for what differs from the thesis.
#include "shading/compute_offsets.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <mutex>

#include "shading/build_vertex_graph.h"
#include "shading/locality_order.h"
#include "shading/solve_screened_poisson.h"

namespace st {
namespace {

// The pixel pass is the keyframe's toon evaluator (lib/toon/toon_evaluator.h): its samples
// are the covered pixels, segment after segment (row-major inside), each with its triangle's
// vertices and barycentric weights; L·N at the light is computed once (ToonEvaluator::Dots,
// the one toon rule's first term) and every measurement after that gathers three vertex
// offsets (ToonEvaluator::Offset).

// Bright fraction per segment: the toon rule L·N + a·O > t (Eq. 4.3) on every pixel, with O
// interpolated over the pixel's triangle (exact integer counts for any thread count).
std::vector<double> Ratios(const ToonEvaluator& ev, std::span<const float> dot,
                           std::span<const double> x, double a) {
  if (x.empty() || a == 0) return ev.RatiosFrom(dot, {}).ratio;
  std::vector<float> term;
  ev.OffsetTerms(x, a, &term);
  return ev.RatiosFrom(dot, term).ratio;
}

// One gather of the offsets x over the segment samples: off[k] = O at sample k (the
// evaluator's Offset, float) and term[k] = a·O in float, exactly what ToonEvaluator::
// OffsetTerms computes. A refinement round's ratios (RatiosFrom(dot, term)), segment means
// (of off) and quantiles (dot + term) all read these instead of gathering three times.
// Allocation-free after the first call (the vectors keep their size).
void GatherOffsets(const ToonEvaluator& ev, std::span<const double> x, double a,
                   std::vector<float>& off, std::vector<float>& term) {
  const std::int64_t n = ev.segment_samples();
  off.resize(static_cast<std::size_t>(n));
  term.resize(static_cast<std::size_t>(n));
  const float af = static_cast<float>(a);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    off[k] = ev.Offset(k, x);
    term[k] = af * off[k];
  }
}

// Desired bright fraction for a segment whose current fraction is r.
double Desired(double r, const OffsetOptions& o, const ToonParams& t) {
  const double w = t.ratio_hi - t.ratio_lo;
  if (o.target == OffsetTarget::kMid) return 0.5 * (t.ratio_lo + t.ratio_hi);
  if (r < t.ratio_lo) return t.ratio_lo + o.inset * w;
  return t.ratio_hi - o.inset * w;
}

// The offset c such that a fraction `want` of `values` (+c) lies above t: c = t − q with q
// the (1 − want) quantile. nth_element on a scratch copy: O(n), deterministic.
double QuantileOffset(std::vector<float>& values, double want, double t) {
  if (values.empty()) return 0;
  const std::size_t n = values.size();
  // Pixels strictly above q are bright; choose q between two order statistics so that
  // round(want·n) pixels exceed it.
  const std::size_t keep = static_cast<std::size_t>(std::llround(want * static_cast<double>(n)));
  if (keep == 0) {
    const float mx = *std::max_element(values.begin(), values.end());
    return t - mx;
  }
  if (keep >= n) {
    const float mn = *std::min_element(values.begin(), values.end());
    return t - mn + 1e-4;
  }
  const std::size_t k = n - keep;  // values[k..n) bright
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  const float hi = values[k];
  const float lo =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k));
  return t - 0.5 * (static_cast<double>(lo) + static_cast<double>(hi));
}

// Step 2: the segment of each vertex's pixel through the center eye, when the vertex is
// visible there; −1 otherwise.
std::vector<std::int32_t> AssignVertices(const Mesh& mesh, const ToonEvaluator& ev,
                                         const EyeView& eye, double visibility_tolerance) {
  const std::size_t nv = mesh.positions.size();
  const int w = ev.width(), h = ev.height();
  std::vector<std::int32_t> out(nv, -1);
  // Pixel → its sample, for the pixels of a segment (−1 elsewhere); a sample's segment is
  // found among the segments' sample ranges (they follow each other in sample order).
  const std::int64_t npx = static_cast<std::int64_t>(ev.object().size());
  std::vector<std::int32_t> sample_of(ev.object().size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < npx; ++i) sample_of[i] = -1;
  const std::int64_t nseg_samples = ev.segment_samples();
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < nseg_samples; ++k)
    sample_of[ev.pixel(k)] = static_cast<std::int32_t>(k);
  std::vector<std::int64_t> seg_end(static_cast<std::size_t>(ev.segment_count()));
  for (int s = 0; s < ev.segment_count(); ++s) seg_end[s] = ev.segment_end(s);
  double dmin = INFINITY, dmax = -INFINITY;
  const std::span<const float> depth = ev.depth();
  const std::span<const std::uint8_t> object = ev.object();
  const std::int64_t nd = static_cast<std::int64_t>(depth.size());
#pragma omp parallel for schedule(static) reduction(min : dmin) reduction(max : dmax)
  for (std::int64_t i = 0; i < nd; ++i)
    if (object[i]) {
      dmin = std::min(dmin, static_cast<double>(depth[i]));
      dmax = std::max(dmax, static_cast<double>(depth[i]));
    }
  const double tol = visibility_tolerance * std::max(dmax - dmin, 1e-12);
  const Eigen::Matrix4d vp = eye.projection * eye.view;
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < n; ++v) {
    const Eigen::Vector3d& p = mesh.positions[v];
    const Eigen::Vector4d c = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    if (!(c.w() > 0)) continue;
    const double fx = (c.x() / c.w() + 1) * 0.5 * w, fy = (1 - c.y() / c.w()) * 0.5 * h;
    if (!(fx >= 0 && fx < w && fy >= 0 && fy < h)) continue;
    const std::size_t i = static_cast<std::size_t>(static_cast<int>(fy)) * w +
                          static_cast<std::size_t>(static_cast<int>(fx));
    const std::int32_t k = sample_of[i];
    if (k < 0) continue;
    const auto tri = ev.vertices(k);
    const std::uint32_t u = static_cast<std::uint32_t>(v);
    const bool touches = tri[0] == u || tri[1] == u || tri[2] == u;
    const double d = (p - eye.position).dot(eye.forward);
    if (!touches && std::abs(d - depth[i]) > tol) continue;
    out[v] = static_cast<std::int32_t>(
        std::upper_bound(seg_end.begin(), seg_end.end(), std::int64_t{k}) - seg_end.begin());
  }
  return out;
}

// The thesis' smoothing (§4.3: "the offset of each vertex 'bleeds' to its neighbouring
// vertices"): targets averaged over the closed one-ring, `iterations` times.
std::vector<double> Bleed(const VertexGraph& graph, std::vector<double> cur, int iterations) {
  std::vector<double> next(cur.size());
  const std::int64_t n = static_cast<std::int64_t>(cur.size());
  for (int it = 0; it < iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (std::int64_t v = 0; v < n; ++v) {
      double s = cur[v];
      for (std::uint32_t k = graph.begin[v]; k < graph.begin[v + 1]; ++k) s += cur[graph.nbr[k]];
      next[v] = s / (1.0 + (graph.begin[v + 1] - graph.begin[v]));
    }
    cur.swap(next);
  }
  return cur;
}

// 1 for vertices more than `rings` edges from every vertex with a segment (BFS).
std::vector<std::uint8_t> FarFrom(const VertexGraph& g, const std::vector<std::int32_t>& vseg,
                                  int rings) {
  const std::size_t nv = vseg.size();
  std::vector<int> dist(nv, -1);
  std::vector<std::uint32_t> front, next;
  for (std::size_t v = 0; v < nv; ++v)
    if (vseg[v] >= 0) dist[v] = 0, front.push_back(static_cast<std::uint32_t>(v));
  for (int d = 1; d <= rings && !front.empty(); ++d) {
    next.clear();
    for (std::uint32_t v : front)
      for (std::uint32_t k = g.begin[v]; k < g.begin[v + 1]; ++k)
        if (dist[g.nbr[k]] < 0) dist[g.nbr[k]] = d, next.push_back(g.nbr[k]);
    front.swap(next);
  }
  std::vector<std::uint8_t> far(nv);
  for (std::size_t v = 0; v < nv; ++v) far[v] = dist[v] < 0;
  return far;
}

// Everything the refinement works on: the pixels, the vertex graph and the linear system.
// The linear solves' options (solve_screened_poisson.h) from the offsets'.
ConjugateGradientOptions SolverOptions(const OffsetOptions& o) {
  ConjugateGradientOptions co;
  co.tolerance = o.solver_tolerance;
  co.preconditioner = o.preconditioner;
  return co;
}

// The structure id of the setup's first smoothing system (ScreenedPoissonProblem::structure).
constexpr std::uint64_t kFirstStructure = 1;

}  // namespace

// (Outside the anonymous namespace: OffsetScratchPool, declared in the header, holds it; GCC's
// -Wsubobject-linkage refuses an internal type there in the unity build.)
// What a call of ComputeOffsets(setup, light) allocates and fills: the refinement's per-vertex
// and per-segment arrays and the solves' workspaces. The setup's pool (OffsetScratchPool)
// keeps it for the next call on that setup, whose arrays then keep their size: no allocation,
// zero fill or first touch again (session 12). Every member is written before it is read in
// each call (or, for MarkBands' `dist` and the blend's `blend_held` / `blend_prev`, left in a
// state every call starts from), so a reused scratch gives the bits of a fresh one.
struct OffsetScratch {
  std::vector<float> dot;         // per sample L·N at the light (ToonEvaluator::Dots)
  std::vector<std::uint8_t> cut;  // per segment: borders cut, its vertices held at its target
  std::vector<int> band;          // per cut segment: rings of its side blended (cut_band)
  // The vertices in a band at a cut border (free in the blend), ascending.
  std::vector<std::uint32_t> blend_list;
  // MarkBands' scratch: per vertex its ring distance (−1 unreached; reset after each call) and
  // the vertices reached, ring by ring.
  std::vector<int> dist;
  std::vector<std::uint32_t> reached;
  std::vector<std::uint8_t> was_in;  // per segment: in range without offsets
  std::vector<std::uint8_t> pinned;  // per vertex: held at 0 (guards a segment in range)
  std::vector<std::uint8_t> held;    // per vertex: pinned, or of a cut segment
  std::vector<double> edge_weight, vtarget;
  std::vector<std::uint8_t> weighted_cut;  // `cut` as edge_weight last saw it (SetEdgeWeights)
  std::vector<double> x;         // offsets O: the smoothing's solution with the cut borders blended
  std::vector<double> smooth;    // the smoothing's last solution (warm start of the next one)
  std::vector<float> off, term;  // GatherOffsets of x: per segment sample O and a·O
  std::vector<double> x_mesh;    // x in the mesh's vertex numbering (OffsetSetup::order only)
  // The solves' workspaces (the smoothing's starts each call as a copy of the setup's first
  // system; the blend's is assembled afresh in each call: SolveStep clears its id).
  ScreenedPoissonWorkspace smooth_ws, blend_ws;
  std::vector<double> around;             // the blend's targets
  std::vector<std::uint8_t> blend_held;   // 0 on blend_prev's vertices, 1 elsewhere
  std::vector<std::uint32_t> blend_prev;  // blend_list as blend_held last saw it
};

// The scratch of the calls that ran on a setup, for the next ones. One is kept: the depth
// objective's two calls at once (the ratio solution's and the initial light's) leave one for
// its two later ones, which run one after the other; a second kept scratch (≈ 35 MB at 369k
// triangles) would lie idle through the search and the check, beside their own memory.
struct OffsetScratchPool {
  std::mutex mutex;
  std::vector<OffsetScratch> free;
};

namespace {

constexpr std::size_t kPooledScratch = 1;

OffsetScratch TakeScratch(const OffsetSetup& S) {
  OffsetScratch s;
  if (S.scratch) {
    const std::lock_guard<std::mutex> lock(S.scratch->mutex);
    if (!S.scratch->free.empty()) {
      s = std::move(S.scratch->free.back());
      S.scratch->free.pop_back();
    }
  }
  return s;
}

void ReturnScratch(const OffsetSetup& S, OffsetScratch&& s) {
  if (!S.scratch) return;
  const std::lock_guard<std::mutex> lock(S.scratch->mutex);
  if (S.scratch->free.size() < kPooledScratch) S.scratch->free.push_back(std::move(s));
}

// The light-independent parts are the prepared setup's (read only, shared by every light);
// the rest is the call's scratch (taken from the setup's pool).
struct Problem : OffsetScratch {
  Problem(const OffsetSetup& s, OffsetScratch&& scratch)
      : OffsetScratch(std::move(scratch)),
        ev(*s.toon),
        toon(s.toon->toon()),
        o(s.options),
        graph(s.vertices->graph),
        vseg(s.segment),
        segment_vertex_begin(s.segment_vertex_begin),
        segment_vertex(s.segment_vertex),
        data_weight(s.data_weight),
        own_weight(s.own_weight),
        order(s.vertices->order),
        rank(s.vertices->rank),
        unit(s.unit_weight),
        none(s.no_weight) {}
  const ToonEvaluator& ev;
  const ToonParams& toon;  // t, the ratio range and a: the evaluator's, nowhere else
  const OffsetOptions& o;
  const VertexGraph& graph;                                // the mesh's (BuildVertexGraph)
  const std::vector<std::int32_t>& vseg;                   // per vertex segment, −1 none
  const std::vector<std::uint32_t>& segment_vertex_begin;  // per segment its vertices (CSR)
  const std::vector<std::uint32_t>& segment_vertex;
  const std::vector<double>& data_weight;  // 1 on assigned vertices
  const std::vector<double>& own_weight;   // per segment: the gain prior (OwnWeight)
  // The stage's vertex numbering (OffsetSetup::order): stage vertex → mesh vertex and back;
  // both empty when it is the mesh's. Every per-vertex array here is in the stage's numbering;
  // the evaluator's samples name mesh vertices.
  const std::vector<std::uint32_t>& order;
  const std::vector<std::uint32_t>& rank;
  const std::vector<double>& unit;  // the blend's edge weights (all 1)
  const std::vector<double>& none;  // the blend's data weights (all 0)
  int iterations = 0;
  // The ids of the structure each system was last assembled for (ScreenedPoissonProblem::
  // structure; 0 = changed since): the smoothing's (held, edge weights) and the blend's (its
  // band) change only with cuts, pins and narrowing, so the rounds in between only rebuild
  // the right-hand side.
  std::uint64_t smooth_structure = 0, blend_structure = 0, structures = 0;
};

// out[order[i]] = v[i]: a per-vertex array of the stage written in the mesh's numbering.
template <typename T>
void ScatterToMesh(const std::vector<std::uint32_t>& order, std::span<const T> v,
                   std::span<T> out) {
  const std::int64_t n = static_cast<std::int64_t>(v.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) out[order[i]] = v[i];
}

// A per-vertex array of the stage in the mesh's numbering (a copy, or `v` itself when the
// numbering is the mesh's).
template <typename T>
std::vector<T> InMeshOrder(const Problem& P, const std::vector<T>& v) {
  if (P.order.empty()) return v;
  std::vector<T> out(v.size());
  ScatterToMesh<T>(P.order, v, out);
  return out;
}

// The offsets x as the evaluator reads them (per mesh vertex): x itself, or scattered into
// P.x_mesh through the stage's order.
std::span<const double> MeshX(Problem& P) {
  if (P.order.empty()) return P.x;
  P.x_mesh.resize(P.x.size());
  ScatterToMesh<double>(P.order, P.x, P.x_mesh);
  return P.x_mesh;
}

// Every edge across the border of a newly cut segment: 0 both ways (the graph is symmetric
// and each vertex's neighbours ascend, so the reverse entry is found by bisection).
void CutBorders(Problem& P, const std::vector<std::uint8_t>& newly_cut) {
  const VertexGraph& g = P.graph;
  const std::int64_t n = static_cast<std::int64_t>(g.vertex_count());
  for (std::int64_t v = 0; v < n; ++v) {
    const std::int32_t a = P.vseg[v];
    if (a < 0 || !newly_cut[a]) continue;
    for (std::uint32_t k = g.begin[v]; k < g.begin[v + 1]; ++k) {
      const std::uint32_t u = g.nbr[k];
      const std::int32_t b = P.vseg[u];
      if (b < 0 || b == a) continue;
      P.edge_weight[k] = 0.0;
      const auto first = g.nbr.begin() + g.begin[u], last = g.nbr.begin() + g.begin[u + 1];
      P.edge_weight[std::lower_bound(first, last, static_cast<std::uint32_t>(v)) - g.nbr.begin()] =
          0.0;
    }
  }
}

// λ on every edge, 0 across a border (two different segments) when either side is cut.
std::vector<double> EdgeWeights(const VertexGraph& g, const std::vector<std::int32_t>& vseg,
                                const std::vector<std::uint8_t>& cut, double lambda) {
  std::vector<double> weight(g.nbr.size());
  const std::int64_t n = static_cast<std::int64_t>(g.vertex_count());
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < n; ++v) {
    const std::int32_t a = vseg[v];
    for (std::uint32_t k = g.begin[v]; k < g.begin[v + 1]; ++k) {
      const std::int32_t b = vseg[g.nbr[k]];
      const bool border = a >= 0 && b >= 0 && a != b;
      weight[k] = border && (cut[a] || cut[b]) ? 0.0 : lambda;
    }
  }
  return weight;
}

// The edge weights after new cuts (EdgeWeights of the setup's cuts, then this). A cut is
// never undone, so only the borders of segments cut since the last call change (and nothing
// does when a round only narrowed bands).
void SetEdgeWeights(Problem& P) {
  const std::size_t ns = P.cut.size();
  assert(P.edge_weight.size() == P.graph.nbr.size() && P.weighted_cut.size() == ns);
  std::vector<std::uint8_t> newly_cut(ns);
  bool any = false;
  for (std::size_t s = 0; s < ns; ++s) {
    newly_cut[s] = P.cut[s] && !P.weighted_cut[s];
    any = any || newly_cut[s];
  }
  if (!any) return;
  P.smooth_structure = 0;
  CutBorders(P, newly_cut);
  P.weighted_cut = P.cut;
}

// The band of every cut segment s: its vertices fewer than band[s] rings (through s) from a
// vertex of another segment, never s's deepest ring (a segment too thin for its band keeps
// its innermost vertices held). Pinned vertices are never in a band. Reads only the cut
// segments' vertices and the rings it reaches (not every vertex of the mesh).
void MarkBands(Problem& P) {
  const std::size_t nv = P.vseg.size(), ns = P.cut.size();
  if (P.dist.size() != nv) P.dist.assign(nv, -1);
  P.blend_list.clear();
  std::vector<int>& dist = P.dist;
  std::vector<int> depth(ns, 0);
  std::vector<std::uint32_t>& reached = P.reached;
  reached.clear();
  auto banded = [&](std::int32_t s) { return s >= 0 && P.band[s] > 0; };
  // Ring 0: banded vertices next to another segment across a border with a cut side. Every
  // such border has a vertex of a cut segment on it, so only those vertices' edges are read
  // (the distances below do not depend on the order of a ring).
  auto seed = [&](std::uint32_t v) {
    if (dist[v] != 0) dist[v] = 0, reached.push_back(v);
  };
  for (std::size_t c = 0; c < ns; ++c) {
    if (!P.cut[c]) continue;
    for (std::uint32_t i = P.segment_vertex_begin[c]; i < P.segment_vertex_begin[c + 1]; ++i) {
      const std::uint32_t w = P.segment_vertex[i];
      for (std::uint32_t k = P.graph.begin[w]; k < P.graph.begin[w + 1]; ++k) {
        const std::uint32_t u = P.graph.nbr[k];
        const std::int32_t b = P.vseg[u];
        if (b < 0 || b == static_cast<std::int32_t>(c)) continue;
        if (banded(static_cast<std::int32_t>(c))) seed(w);
        if (banded(b)) seed(u);
      }
    }
  }
  // Rings 1, 2, ... through each vertex's own segment: reached[ring_begin, ring_end) is ring d − 1.
  // Only up to ring cut_band: a band is never wider (band[s] ≤ cut_band), so depth[s] capped
  // there decides min(band[s], depth[s]) as the segment's full depth would.
  const std::size_t rings = static_cast<std::size_t>(std::max(P.o.cut_band, 0));
  for (std::size_t ring_begin = 0, d = 1; ring_begin < reached.size() && d <= rings; ++d) {
    const std::size_t ring_end = reached.size();
    for (std::size_t i = ring_begin; i < ring_end; ++i) {
      const std::uint32_t v = reached[i];
      for (std::uint32_t k = P.graph.begin[v]; k < P.graph.begin[v + 1]; ++k) {
        const std::uint32_t u = P.graph.nbr[k];
        if (dist[u] < 0 && P.vseg[u] == P.vseg[v]) {
          dist[u] = static_cast<int>(d);
          depth[P.vseg[u]] = static_cast<int>(d);
          reached.push_back(u);
        }
      }
    }
    ring_begin = ring_end;
  }
  for (std::uint32_t v : reached) {
    const std::int32_t s = P.vseg[v];
    if (banded(s) && dist[v] < std::min(P.band[s], depth[s]) && !P.pinned[v])
      P.blend_list.push_back(v);
  }
  for (std::uint32_t v : reached) dist[v] = -1;
  std::sort(P.blend_list.begin(), P.blend_list.end());
}

// The blend of the cut borders: the band vertices are solved for the harmonic (uniform
// graph Laplacian) interpolation between everything around them, held at the solution —
// the segment's interior at its target, the neighbours' vertices where the solve put them.
// The neighbours' vertices do not move; only what a cut segment's side shows changes.
void BlendBands(Problem& P) {
  if (P.blend_list.empty()) return;
  const std::size_t nv = P.vseg.size();
  // blend_held: 0 in the band, 1 elsewhere, updated at the vertices that left or joined it only.
  const bool same =
      P.blend_held.size() == nv && P.blend_structure != 0 && P.blend_list == P.blend_prev;
  if (P.blend_held.size() != nv) P.blend_held.assign(nv, 1);
  for (std::uint32_t v : P.blend_prev) P.blend_held[v] = 1;
  for (std::uint32_t v : P.blend_list) P.blend_held[v] = 0;
  P.blend_prev = P.blend_list;
  if (!same) P.blend_structure = ++P.structures;
  P.around.assign(P.x.begin(), P.x.end());
  ScreenedPoissonProblem sp;
  sp.graph = &P.graph;
  sp.edge_weight = P.unit;
  sp.data_weight = P.none;
  sp.target = P.around;
  sp.held = P.blend_held;
  sp.structure = P.blend_structure;
  const ConjugateGradientOptions co = SolverOptions(P.o);
  P.iterations += SolveScreenedPoisson(sp, co, &P.x, &P.blend_ws).iterations;
}

// Warm start: the last solution, moved by each vertex's change of target (inside a segment
// the solution follows its target; only borders and unseen parts are left to iterate on).
void Solve(Problem& P, const std::vector<double>& seg_target) {
  const std::size_t nv = P.vseg.size();
  bool same = P.smooth_structure != 0;
  // The vectors' data as locals: a byte store may alias anything, so through P every
  // iteration would reload every pointer.
  const std::int32_t* vseg = P.vseg.data();
  const std::uint8_t *pinned = P.pinned.data(), *cut = P.cut.data();
  const double* seg = seg_target.data();
  double *smooth = P.smooth.data(), *vtarget = P.vtarget.data();
  std::uint8_t* held = P.held.data();
  for (std::size_t v = 0; v < nv; ++v) {
    const std::int32_t s = vseg[v];
    const double t = pinned[v] || s < 0 ? 0.0 : seg[s];
    smooth[v] += t - vtarget[v];
    vtarget[v] = t;
    const std::uint8_t h = pinned[v] || (s >= 0 && cut[s]);
    same &= held[v] == h;
    held[v] = h;
  }
  if (!same) P.smooth_structure = ++P.structures;
  ScreenedPoissonProblem sp;
  sp.graph = &P.graph;
  sp.edge_weight = P.edge_weight;
  sp.data_weight = P.data_weight;
  sp.target = P.vtarget;
  sp.held = P.held;
  sp.structure = P.smooth_structure;
  const ConjugateGradientOptions co = SolverOptions(P.o);
  P.iterations += SolveScreenedPoisson(sp, co, &P.smooth, &P.smooth_ws).iterations;
  P.x.resize(nv);
  smooth = P.smooth.data();
  double* x = P.x.data();
  for (std::size_t v = 0; v < nv; ++v)
    x[v] = smooth[v] = std::isfinite(smooth[v]) ? smooth[v] : 0.0;
  BlendBands(P);
  // Only the blend's free rows (in its band) can have changed since the loop above.
  for (std::uint32_t v : P.blend_list)
    if (!std::isfinite(P.x[v])) P.x[v] = 0.0;
}

// Mean of a·O over each segment's pixels (from P.off: GatherOffsets of P.x first).
std::vector<double> MeanPixelOffsets(const Problem& P) {
  std::vector<double> m(static_cast<std::size_t>(P.ev.segment_count()), 0.0);
  const std::int64_t ns = static_cast<std::int64_t>(m.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t s = 0; s < ns; ++s) {
    double sum = 0;
    for (std::int64_t k = P.ev.segment_begin(s); k < P.ev.segment_end(s); ++k) sum += P.off[k];
    const std::int64_t n = P.ev.pixels(s);
    m[s] = n == 0 ? 0 : P.toon.aggressiveness * sum / double(n);
  }
  return m;
}

// A segment's a-priori gain: the share of its pixels' interpolation weight that comes from
// its own vertices (a target change reaches the rest of a pixel only through smoothing).
std::vector<double> OwnWeight(const ToonEvaluator& ev, const std::vector<std::int32_t>& vseg) {
  std::vector<double> gain(static_cast<std::size_t>(ev.segment_count()), 1.0);
  const std::int64_t ns = static_cast<std::int64_t>(gain.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t s = 0; s < ns; ++s) {
    double sum = 0;
    for (std::int64_t k = ev.segment_begin(s); k < ev.segment_end(s); ++k) {
      const auto t = ev.vertices(k);
      const auto b = ev.weights(k);
      for (int j = 0; j < 3; ++j)
        if (vseg[t[j]] == static_cast<std::int32_t>(s)) sum += b[j];
    }
    const std::int64_t n = ev.pixels(s);
    gain[s] = n == 0 ? 1.0 : std::clamp(sum / double(n), 0.1, 1.0);
  }
  return gain;
}

// Step 4: re-measure at the solved-for aggressiveness and correct the target of every
// segment that is out of range (also one that was in range and got pushed out): by the
// uniform shift of a·O that puts the desired fraction above t, divided by the segment's
// gain (how much of a target change reaches its pixels; secant estimate from the last
// round). kAdaptive cuts a segment free of its neighbours when it still fails after
// `cut_after` rounds. `active[s]` = the segment may get a target.
int Refine(Problem& P, const std::vector<std::uint8_t>& active, int rounds,
           std::vector<double>& target, std::size_t* cut_count) {
  const OffsetOptions& o = P.o;
  const ToonParams& toon = P.toon;
  const double a = toon.aggressiveness;
  const double cap = o.max_offset / a;
  const std::size_t ns = target.size();
  std::vector<double> gain = P.own_weight, prev_target = target, prev_mean;
  std::vector<std::uint8_t> has_prev(ns, 0);
  std::vector<int> since(ns, 0);  // rounds since the segment's borders last changed
  std::vector<float> scratch;
  int done = 0;
  for (int it = 0; it < rounds; ++it, ++done) {
    GatherOffsets(P.ev, MeshX(P), a, P.off, P.term);
    const auto now = P.ev.RatiosFrom(P.dot, P.term).ratio;
    const auto mean = MeanPixelOffsets(P);
    bool changed = false, cuts = false;
    for (std::size_t s = 0; s < ns; ++s) {
      if (has_prev[s] && std::abs(a * (target[s] - prev_target[s])) > 1e-4)
        gain[s] =
            std::clamp((mean[s] - prev_mean[s]) / (a * (target[s] - prev_target[s])), 0.05, 1.0);
      prev_target[s] = target[s];
      has_prev[s] = 1;
      if (RatioInRange(now[s], toon)) continue;
      ++since[s];
      if (!active[s]) {
        // Out of range and not refined (too few vertices, or pinned): a segment that was in
        // range stops lending its side to a neighbour's cut.
        if (P.was_in[s] && P.band[s] > 0 && since[s] >= o.narrow_after)
          --P.band[s], since[s] = 0, cuts = true;
        continue;
      }
      const bool capped = std::abs(target[s]) >= cap;
      if (o.borders == OffsetBorders::kAdaptive && (it >= o.cut_after || capped) && !P.cut[s]) {
        P.cut[s] = 1;
        P.band[s] = o.cut_band;
        cuts = true;
        has_prev[s] = 0;  // the response changes with the cut
        since[s] = 0;
        ++*cut_count;
      } else if (P.band[s] > 0 && (since[s] >= o.narrow_after || capped)) {
        --P.band[s];  // the blend costs this segment its range: narrow it
        cuts = true;
        has_prev[s] = 0;
        since[s] = 0;
      }
      scratch.clear();
      for (std::int64_t k = P.ev.segment_begin(s); k < P.ev.segment_end(s); ++k)
        scratch.push_back(P.dot[k] + P.term[k]);
      const double need = QuantileOffset(scratch, Desired(now[s], o, toon), toon.threshold);
      const double next = std::clamp(target[s] + need / (a * gain[s]), -cap, cap);
      if (next != target[s]) {
        target[s] = next;
        changed = true;
      }
    }
    prev_mean = mean;
    if (!changed && !cuts) break;
    if (cuts) SetEdgeWeights(P), MarkBands(P);
    Solve(P, target);
  }
  return done;
}

// Holds every vertex of the triangles under segment s's pixels at exactly 0, so s shows
// its ratio without offsets.
void Pin(Problem& P, std::size_t s) {
  for (std::int64_t k = P.ev.segment_begin(static_cast<int>(s));
       k < P.ev.segment_end(static_cast<int>(s)); ++k)
    for (std::uint32_t v : P.ev.vertices(k)) P.pinned[P.rank.empty() ? v : P.rank[v]] = 1;
}

}  // namespace

std::string ValidateOffsetOptions(const OffsetOptions& o) {
  if (!(o.inset >= 0 && o.inset <= 0.5)) return "offset inset must be in [0, 0.5]";
  if (!(o.smoothing >= 0 && std::isfinite(o.smoothing))) return "--offset-smoothing must be >= 0";
  if (!(o.fade > 0)) return "offset fade must be > 0";
  if (o.bleed_iterations < 0) return "bleed iterations must be >= 0";
  if (!(o.visibility_tolerance > 0)) return "visibility tolerance must be > 0";
  if (o.refine_iterations < 0 || o.cut_after < 0 || o.narrow_after < 0)
    return "refine iterations must be >= 0";
  if (o.cut_band < 0) return "--offset-cut-band must be >= 0 (rings)";
  if (o.min_vertices < 0) return "minimum vertices must be >= 0";
  if (!(o.max_offset > 0)) return "maximum offset must be > 0";
  if (!(o.solver_tolerance > 0 && o.solver_tolerance < 1))
    return "solver tolerance must be in (0, 1)";
  return {};
}

namespace {

// Step 2 and the reachable segments: the vertex assignment and per segment its visible
// vertices (light-independent, into the setup).
void AssignStep(const Mesh& mesh, const ToonEvaluator& ev, const EyeView& eye, OffsetSetup& S) {
  const std::size_t ns = static_cast<std::size_t>(ev.segment_count());
  S.segment = AssignVertices(mesh, ev, eye, S.options.visibility_tolerance);
  S.own_weight = OwnWeight(ev, S.segment);  // reads the samples' (mesh) vertices
  const std::vector<std::uint32_t>& order = S.vertices->order;
  if (!order.empty()) {
    std::vector<std::int32_t> stage(S.segment.size());
    for (std::size_t i = 0; i < stage.size(); ++i) stage[i] = S.segment[order[i]];
    S.segment = std::move(stage);
  }
  S.visible_vertices.assign(ns, 0);
  for (auto s : S.segment)
    if (s >= 0) ++S.visible_vertices[s], ++S.assigned_vertices;
  S.segment_vertex_begin.assign(ns + 1, 0);
  for (std::size_t s = 0; s < ns; ++s)
    S.segment_vertex_begin[s + 1] =
        S.segment_vertex_begin[s] + static_cast<std::uint32_t>(S.visible_vertices[s]);
  S.segment_vertex.resize(S.assigned_vertices);
  std::vector<std::uint32_t> fill(S.segment_vertex_begin.begin(), S.segment_vertex_begin.end() - 1);
  for (std::size_t v = 0; v < S.segment.size(); ++v)
    if (S.segment[v] >= 0) S.segment_vertex[fill[S.segment[v]]++] = static_cast<std::uint32_t>(v);
  S.reachable.resize(ns);
  for (std::size_t s = 0; s < ns; ++s)
    S.reachable[s] = S.visible_vertices[s] >= S.options.min_vertices;
}

// The first smoothing system of the setup (SolveStep's start, before any light): data and
// edge weights, the vertices beyond the fade and of cut segments held, and its assembly.
void FirstSystemStep(OffsetSetup& S) {
  const std::size_t nv = S.segment.size(), ns = S.visible_vertices.size();
  const OffsetOptions& o = S.options;
  const VertexGraph& graph = S.vertices->graph;
  S.data_weight.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) S.data_weight[v] = S.segment[v] >= 0 ? 1.0 : 0.0;
  S.far = FarFrom(graph, S.segment, static_cast<int>(std::ceil(o.fade)));
  S.cut.assign(ns, o.borders == OffsetBorders::kCut ? 1 : 0);
  S.edge_weight = EdgeWeights(graph, S.segment, S.cut, o.smoothing * o.smoothing);
  S.held.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    S.held[v] = S.far[v] || (S.segment[v] >= 0 && S.cut[S.segment[v]]);
  ScreenedPoissonProblem sp;
  sp.graph = &graph;
  sp.edge_weight = S.edge_weight;
  sp.data_weight = S.data_weight;
  sp.held = S.held;
  sp.structure = kFirstStructure;
  AssembleScreenedPoisson(sp, SolverOptions(o), &S.assembled);
  S.unit_weight.assign(graph.nbr.size(), 1.0);
  S.no_weight.assign(nv, 0.0);
}

// Step 1: per-segment targets (thesis §4.3: "the dot products ... are sorted ... the offset
// is the difference between the threshold and the dot product of the percentile"), in
// stored units: the runtime adds a·O. Segments in range, or not reachable, get 0.
std::vector<double> TargetStep(const Problem& P, const OffsetResult& r,
                               const std::vector<std::uint8_t>& reachable) {
  const std::size_t ns = reachable.size();
  const double a = P.toon.aggressiveness, cap = P.o.max_offset / a;
  std::vector<double> target(ns, 0.0);
  if (!(a > 0)) return target;
  const std::int64_t n = static_cast<std::int64_t>(ns);
#pragma omp parallel
  {
    std::vector<float> scratch;  // per thread; each segment's target is its own
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t s = 0; s < n; ++s) {
      if (RatioInRange(r.ratio[s], P.toon) || !reachable[s]) continue;
      const int si = static_cast<int>(s);
      scratch.assign(P.dot.begin() + P.ev.segment_begin(si), P.dot.begin() + P.ev.segment_end(si));
      const double q = QuantileOffset(scratch, Desired(r.ratio[s], P.o, P.toon), P.toon.threshold);
      target[s] = std::clamp(q / a, -cap, cap);
    }
  }
  return target;
}

// Steps 3–5 with the solve (OffsetMethod::kSolve): screened Poisson (W + λL) O = W·target,
// W = 1 on assigned vertices, 0 elsewhere (harmonic fill); offsets fade to 0 over `fade`
// rings beyond what was seen (vertices farther from every assigned vertex are held at 0 and
// cost the solver nothing); refinement; then the guarantee: a segment in range without
// offsets that the smoothing still pushes out is pinned (its pixels show exactly no offset)
// and the rest refined again; pinned segments can never fail again, so this ends.
void SolveStep(const OffsetSetup& S, Problem& P, std::vector<std::uint8_t> active,
               std::vector<double>& target, OffsetResult& r) {
  const std::size_t nv = P.vseg.size(), ns = target.size();
  const OffsetOptions& o = P.o;
  // The setup's first system, assembled (Solve finds `held` unchanged and keeps it).
  P.vtarget.assign(nv, 0.0);
  P.pinned = S.far;
  P.held = S.held;
  P.cut = S.cut;
  P.weighted_cut = S.cut;
  P.edge_weight = S.edge_weight;
  P.smooth_ws = S.assembled;
  P.blend_ws.structure = 0;  // a scratch's blend system is of an earlier call's band
  P.smooth_structure = P.structures = kFirstStructure;
  P.band.assign(ns, o.cut_band);
  if (o.borders == OffsetBorders::kCut) r.cut_segments = ns;
  MarkBands(P);
  Solve(P, target);
  r.refine_rounds = Refine(P, active, o.refine_iterations, target, &r.cut_segments);
  for (;;) {
    GatherOffsets(P.ev, MeshX(P), P.toon.aggressiveness, P.off, P.term);
    const auto now = P.ev.RatiosFrom(P.dot, P.term).ratio;
    bool any = false;
    for (std::size_t s = 0; s < ns; ++s)
      if (RatioInRange(r.ratio[s], P.toon) && !RatioInRange(now[s], P.toon)) {
        Pin(P, s);
        active[s] = 0;
        target[s] = 0;
        ++r.pinned_segments;
        any = true;
      }
    if (!any) break;
    MarkBands(P);
    Solve(P, target);
    r.refine_rounds += Refine(P, active, 3, target, &r.cut_segments);
  }
}

// The result's measurements of the final offsets: ratios at a = 1 and at the baked a, the
// in-range shares, the reachable share, the largest jump across an edge.
void MeasureStep(const Problem& P, const std::vector<std::uint8_t>& reachable, OffsetResult& r) {
  const double a = P.toon.aggressiveness;
  for (std::size_t s = 0; s < P.cut.size(); ++s)
    if (P.cut[s] && P.band[s] == 0) ++r.hard_cut_segments;
  r.ratio_offsets = Ratios(P.ev, P.dot, r.offset, 1.0);
  r.ratio_offsets_default = Ratios(P.ev, P.dot, r.offset, a);
  r.in_range_offsets = P.ev.InRange(r.ratio_offsets);
  r.in_range_offsets_default = P.ev.InRange(r.ratio_offsets_default);
  std::size_t ok = 0;
  for (std::size_t s = 0; s < reachable.size(); ++s)
    if (reachable[s]) {
      ++r.reachable_segments;
      if (RatioInRange(r.ratio_offsets_default[s], P.toon)) ++ok;
    }
  r.in_range_offsets_reachable =
      r.reachable_segments ? double(ok) / double(r.reachable_segments) : 1.0;
  // Over the stage's graph and numbering (P.x is r.offset in it; a max in any order is exact).
  const std::size_t nv = P.x.size();
  for (std::size_t v = 0; v < nv; ++v)
    for (std::uint32_t k = P.graph.begin[v]; k < P.graph.begin[v + 1]; ++k)
      r.max_edge_jump = std::max(r.max_edge_jump, std::abs(P.x[v] - P.x[P.graph.nbr[k]]));
}

}  // namespace

OffsetMesh PrepareOffsetMesh(const Mesh& mesh, const OffsetOptions& o) {
  OffsetMesh m;
  if (mesh.vertex_count() >= o.locality_min_vertices) {
    m.graph = BuildVertexGraph(mesh, &m.order);
    m.rank = InverseOrder(m.order);
  } else {
    m.graph = BuildVertexGraph(mesh);
  }
  return m;
}

OffsetSetup PrepareOffsets(const Mesh& mesh, const ToonEvaluator& ev, const EyeView& eye,
                           const OffsetOptions& o, std::shared_ptr<const OffsetMesh> mesh_record) {
  assert(ValidateOffsetOptions(o).empty());
  assert(ev.vertex_count() == mesh.positions.size());
  assert(ev.has_triangles() || ev.segment_samples() == 0);
  OffsetSetup S;
  S.mesh = &mesh;
  S.toon = &ev;
  S.options = o;
  S.scratch = std::make_shared<OffsetScratchPool>();
  S.vertices = mesh_record ? std::move(mesh_record)
                           : std::make_shared<const OffsetMesh>(PrepareOffsetMesh(mesh, o));
  // The record is of this mesh's triangles and of these options' numbering.
  assert(S.vertices->graph.vertex_count() == mesh.vertex_count());
  assert(S.vertices->order.empty() == (mesh.vertex_count() < o.locality_min_vertices));
  AssignStep(mesh, ev, eye, S);
  if (ev.toon().aggressiveness > 0 && o.method == OffsetMethod::kSolve) FirstSystemStep(S);
  return S;
}

OffsetResult ComputeOffsets(const Mesh& mesh, const ToonEvaluator& ev, const EyeView& eye,
                            const Eigen::Vector3d& light, const OffsetOptions& o) {
  return ComputeOffsets(PrepareOffsets(mesh, ev, eye, o), light);
}

OffsetResult ComputeOffsets(const OffsetSetup& S, const Eigen::Vector3d& light) {
  assert(S.mesh != nullptr && S.toon != nullptr);
  const ToonEvaluator& ev = *S.toon;
  const OffsetOptions& o = S.options;
  const std::size_t nv = S.segment.size(), ns = S.visible_vertices.size();
  const double a = ev.toon().aggressiveness;
  OffsetResult r;
  r.aggressiveness = a;
  Problem P(S, TakeScratch(S));
  ev.Dots(light, &P.dot);
  r.ratio = Ratios(ev, P.dot, {}, 0);
  r.in_range = ev.InRange(r.ratio);
  P.was_in.resize(ns);
  for (std::size_t s = 0; s < ns; ++s) P.was_in[s] = RatioInRange(r.ratio[s], P.toon);
  r.visible_vertices = S.visible_vertices;
  r.assigned_vertices = S.assigned_vertices;
  std::vector<double> target = TargetStep(P, r, S.reachable);
  P.x.assign(nv, 0.0);
  P.smooth.assign(nv, 0.0);
  if (a > 0 && o.method == OffsetMethod::kBleed) {
    std::vector<double> t(nv, 0.0);
    for (std::size_t v = 0; v < t.size(); ++v)
      if (P.vseg[v] >= 0) t[v] = target[P.vseg[v]];
    P.x = Bleed(P.graph, std::move(t), o.bleed_iterations);
  } else if (a > 0) {
    SolveStep(S, P, S.reachable, target, r);
  }
  r.offset = InMeshOrder(P, P.x);
  r.segment = InMeshOrder(P, P.vseg);
  r.segment_target = target;
  r.solver_iterations = P.iterations;
  MeasureStep(P, S.reachable, r);
  ReturnScratch(S, std::move(static_cast<OffsetScratch&>(P)));
  return r;
}

}  // namespace st
