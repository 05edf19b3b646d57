// Mesh checks and repair without moving geometry (foundation issue, docs/input.md).
// Order matters: (1) drop degenerate triangles, (2) drop duplicates, (3) pair the
// triangles around every edge, (4) split vertices whose triangles form several fans under
// that pairing (this resolves non-manifold edges and vertices in one mechanism),
// (5) detach what is still non-manifold, (6) orient each component consistently and
// closed components outward. Input vertex indices never change; copies are appended.
#include "mesh/repair_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mesh/mesh_stats.h"
#include "mesh/mesh_topology.h"

namespace st {
namespace {

using detail::HalfEdge;

constexpr std::uint32_t kNone = UINT32_MAX;

// For every triangle corner edge (3 per triangle), the (tri*3+corner) it is paired with,
// or kNone when it is a boundary (or left unpaired on a non-manifold edge). *nonmanifold
// (when given) tells whether some edge has more than two triangles.
std::vector<std::uint32_t> PairEdges(const Mesh& mesh, bool* nonmanifold = nullptr) {
  if (nonmanifold) *nonmanifold = false;
  std::vector<std::uint32_t> mate(mesh.triangles.size() * 3, kNone);
  const std::vector<HalfEdge> he = detail::SortedHalfEdges(mesh);
  std::vector<char> taken;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const std::size_t n = j - i;
    if (n == 2) {
      std::uint32_t a = he[i].tri * 3 + he[i].corner, b = he[i + 1].tri * 3 + he[i + 1].corner;
      mate[a] = b;
      mate[b] = a;
    } else if (n > 2) {
      if (nonmanifold) *nonmanifold = true;
      // Pair greedily in triangle order, preferring a partner of opposite direction (a
      // consistently oriented sheet); the rest stay unpaired and are split apart below.
      taken.assign(n, 0);
      for (std::size_t x = 0; x < n; ++x) {
        if (taken[x]) continue;
        std::size_t partner = n;
        for (std::size_t y = x + 1; y < n; ++y)
          if (!taken[y] && he[i + y].forward != he[i + x].forward) {
            partner = y;
            break;
          }
        if (partner == n) continue;
        taken[x] = taken[partner] = 1;
        std::uint32_t a = he[i + x].tri * 3 + he[i + x].corner;
        std::uint32_t b = he[i + partner].tri * 3 + he[i + partner].corner;
        mate[a] = b;
        mate[b] = a;
      }
    }
    i = j;
  }
  return mate;
}

// Gives every extra fan of a vertex its own copy of the vertex. Returns copies made.
std::size_t SplitFans(Mesh& mesh, const std::vector<std::uint32_t>& mate,
                      std::vector<std::uint32_t>& source) {
  const detail::VertexTriangles vt = detail::BuildVertexTriangles(mesh);
  const std::size_t nv = mesh.positions.size();
  std::size_t copies = 0;
  std::vector<std::uint32_t> parent;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t b = vt.offset[v], n = vt.offset[v + 1] - b;
    if (n <= 1) continue;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    auto local = [&](std::uint32_t tri) {
      return static_cast<std::uint32_t>(
          std::lower_bound(vt.tri.begin() + b, vt.tri.begin() + b + n, tri) - vt.tri.begin() - b);
    };
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t t = vt.tri[b + i];
      const Tri& tr = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        // Edges of t that touch v: (k, k+1) where either end is v.
        if (tr[k] != v && tr[(k + 1) % 3] != v) continue;
        const std::uint32_t m = mate[t * 3 + k];
        if (m == kNone) continue;
        const std::uint32_t j = local(m / 3);
        if (j >= n) continue;
        std::uint32_t ri = find(i), rj = find(j);
        if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
      }
    }
    // Fan containing the lowest triangle keeps v; each other fan gets a new vertex.
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t r = find(i);
      if (r == 0 || r != i) continue;
      const std::uint32_t nvtx = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(mesh.positions[v]);
      if (!mesh.normals.empty()) mesh.normals.push_back(mesh.normals[v]);
      source.push_back(source[v]);
      ++copies;
      for (std::uint32_t q = 0; q < n; ++q) {
        if (find(q) != r) continue;
        for (auto& c : mesh.triangles[vt.tri[b + q]])
          if (c == v) c = nvtx;
      }
    }
  }
  return copies;
}

// One triangle's term of the signed volume (times 6): the same expression everywhere below.
inline double VolumeTerm(const Mesh& mesh, const Tri& t) {
  return mesh.positions[t[0]].dot(mesh.positions[t[1]].cross(mesh.positions[t[2]]));
}

// Whether the sum of every triangle's VolumeTerm in triangle order (one serial pass: the
// general case's sum for one component) is negative, found in parallel when the sign is
// certain (issue 20: the serial pass was ~12 M instructions at 369k triangles on the load's
// critical path). Fixed chunks of triangles (independent of the thread count) are summed in
// order, with the sum A of the terms' magnitudes. Any summation order of n terms is within
// γ(n-1)·Σ|term| of their exact sum (γ(k) = k·u / (1 - k·u), u = 2^-53; Higham, "Accuracy
// and Stability of Numerical Algorithms", 2nd ed., §4.2), so where the chunked sum S has
// |S| > 4·n·u·A (which exceeds 2·γ(n)·Σ|term| for n < 2^50), the exact sum and the serial
// sum both have S's sign. Otherwise (a volume near zero, or a non-finite term) the serial pass
// decides: the same answer as the serial pass for every mesh.
bool VolumeIsNegative(const Mesh& mesh) {
  constexpr std::int64_t kChunk = 8192;
  const auto nt = static_cast<std::int64_t>(mesh.triangles.size());
  const std::int64_t chunks = (nt + kChunk - 1) / kChunk;
  std::vector<double> sum(static_cast<std::size_t>(chunks)), size(sum.size());
#pragma omp parallel for schedule(static) if (nt >= 20000)
  for (std::int64_t c = 0; c < chunks; ++c) {
    double s = 0, a = 0;
    for (std::int64_t t = c * kChunk; t < std::min(nt, (c + 1) * kChunk); ++t) {
      const double x = VolumeTerm(mesh, mesh.triangles[t]);
      s += x;
      a += std::abs(x);
    }
    sum[c] = s;
    size[c] = a;
  }
  double s = 0, a = 0;
  for (std::int64_t c = 0; c < chunks; ++c) {
    s += sum[c];
    a += size[c];
  }
  const double u = std::ldexp(1.0, -53);
  if (std::isfinite(s) && std::isfinite(a) && std::abs(s) > 4.0 * static_cast<double>(nt) * u * a)
    return s < 0;
  double volume = 0;
  for (const Tri& t : mesh.triangles) volume += VolumeTerm(mesh, t);
  return volume < 0;
}

// A closed, oriented, manifold mesh without degenerate or duplicate triangles: steps (1)-(5)
// change nothing and every component is consistently wound, so only (6)'s outward flip of
// components with negative volume remains. Without non-manifold vertices, components through
// shared vertices are the components through paired edges that (6) walks.
std::size_t OrientCleanClosed(Mesh& mesh, std::size_t components) {
  if (components == 1) {
    // One component (the usual input): its volume is the sum in triangle order, as in the
    // general case (VolumeIsNegative); no union-find needed.
    if (!VolumeIsNegative(mesh)) return 0;
    for (Tri& t : mesh.triangles) std::swap(t[1], t[2]);
    return mesh.triangles.size();
  }
  detail::UnionFind uf(mesh.positions.size());
  for (const Tri& t : mesh.triangles) {
    uf.Union(t[0], t[1]);
    uf.Union(t[1], t[2]);
  }
  std::vector<double> volume(mesh.positions.size(), 0.0);
  for (const Tri& t : mesh.triangles) volume[uf.Find(t[0])] += VolumeTerm(mesh, t);
  std::size_t flipped = 0;
  for (Tri& t : mesh.triangles)
    if (volume[uf.Find(t[0])] < 0) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  return flipped;
}

void ReportFlipped(RepairReport& r) {
  if (r.triangles_flipped)
    r.repairs.push_back("reoriented " + std::to_string(r.triangles_flipped) +
                        " triangles (consistent winding, closed parts outward)");
}

}  // namespace

Status RepairMesh(Mesh& mesh, const std::string& name, const RepairOptions& options,
                  RepairReport* report, const MeshStats* stats) {
  RepairReport local;
  RepairReport& r = report ? *report : local;
  r = RepairReport{};
  r.source_vertex.resize(mesh.positions.size());
  std::iota(r.source_vertex.begin(), r.source_vertex.end(), 0u);

  if (options.strict) {
    const MeshStats s = stats ? *stats : ComputeMeshStats(mesh);
    std::vector<std::string> bad;
    if (s.degenerate_triangles)
      bad.push_back(std::to_string(s.degenerate_triangles) + " degenerate triangles");
    if (s.duplicate_triangles)
      bad.push_back(std::to_string(s.duplicate_triangles) + " duplicate triangles");
    if (s.nonmanifold_edges)
      bad.push_back(std::to_string(s.nonmanifold_edges) + " non-manifold edges");
    if (s.nonmanifold_vertices)
      bad.push_back(std::to_string(s.nonmanifold_vertices) + " non-manifold vertices");
    if (!s.oriented) bad.push_back("inconsistent orientation");
    if (!bad.empty()) {
      std::string m = name + ": mesh needs repair (";
      for (size_t i = 0; i < bad.size(); ++i) m += (i ? ", " : "") + bad[i];
      return InvalidInput(m +
                          ") and --strict refuses to repair: fix it in the modelling tool, "
                          "or drop --strict to let stereotoon repair it");
    }
  }

  if (stats && stats->closed && stats->oriented && stats->degenerate_triangles == 0 &&
      stats->duplicate_triangles == 0 && stats->nonmanifold_edges == 0 &&
      stats->nonmanifold_vertices == 0 && !mesh.triangles.empty()) {
    r.triangles_flipped = OrientCleanClosed(mesh, stats->components);
    ReportFlipped(r);
    return Status::Ok();
  }

  // (1) and (2): degenerate and duplicate triangles, keeping the first of each corner set.
  {
    const std::vector<char> repeated = detail::RepeatedTriangles(mesh);
    std::vector<char> drop(mesh.triangles.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (repeated[t])
        drop[t] = 2;
      else if (detail::IsDegenerate(mesh, mesh.triangles[t]))
        drop[t] = 1;
    }
    std::size_t w = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (drop[t] == 1) ++r.degenerate_removed;
      if (drop[t] == 2) ++r.duplicates_removed;
      if (drop[t]) continue;
      mesh.triangles[w] = mesh.triangles[t];
      if (!mesh.triangle_source.empty()) mesh.triangle_source[w] = mesh.triangle_source[t];
      ++w;
    }
    mesh.triangles.resize(w);
    if (!mesh.triangle_source.empty()) mesh.triangle_source.resize(w);
    if (r.degenerate_removed)
      r.repairs.push_back("removed " + std::to_string(r.degenerate_removed) +
                          " degenerate (zero-area) triangles");
    if (r.duplicates_removed)
      r.repairs.push_back("removed " + std::to_string(r.duplicates_removed) +
                          " duplicate triangles (same three vertices as an earlier one)");
  }
  if (mesh.triangles.empty()) {
    return InvalidInput(name + ": every triangle is degenerate: nothing left to process");
  }

  // (3)-(5): pairing and fan splitting, repeated while edges with more than two
  // triangles remain (fans can join again around both ends of such an edge). What is
  // still non-manifold after a few rounds is detached: each triangle beyond the first
  // paired two on such an edge gets its own three vertex copies (rare; always manifold).
  std::vector<std::uint32_t> mate;
  std::size_t fan_copies = 0, detached = 0;
  bool mate_current = false;
  for (int round = 0; round < 6; ++round) {
    bool nonmanifold_edges = false;
    mate = PairEdges(mesh, &nonmanifold_edges);
    fan_copies += SplitFans(mesh, mate, r.source_vertex);
    if (!nonmanifold_edges) {
      // Splitting fans only renames the vertices of whole fans: edges never merge and mated
      // triangles stay together, so no edge gains a third triangle and `mate` still
      // describes the mesh (the usual case: one pairing for the whole repair).
      mate_current = true;
      break;
    }
    const std::vector<HalfEdge> he = detail::SortedHalfEdges(mesh);
    std::vector<char> detach(mesh.triangles.size(), 0);
    bool any = false;
    for (std::size_t i = 0; i < he.size();) {
      std::size_t j = i;
      while (j < he.size() && he[j].key == he[i].key) ++j;
      if (j - i > 2) {
        any = true;
        if (round >= 2) {
          // Keep the lowest paired couple, detach the others.
          std::uint32_t keep_a = kNone, keep_b = kNone;
          for (std::size_t k = i; k < j && keep_a == kNone; ++k) {
            const std::uint32_t m = mate[he[k].tri * 3 + he[k].corner];
            if (m != kNone) {
              keep_a = he[k].tri;
              keep_b = m / 3;
            }
          }
          for (std::size_t k = i; k < j; ++k)
            if (he[k].tri != keep_a && he[k].tri != keep_b) detach[he[k].tri] = 1;
        }
      }
      i = j;
    }
    if (!any) break;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (!detach[t]) continue;
      ++detached;
      for (auto& c : mesh.triangles[t]) {
        const std::uint32_t nvtx = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(mesh.positions[c]);
        if (!mesh.normals.empty()) mesh.normals.push_back(mesh.normals[c]);
        r.source_vertex.push_back(r.source_vertex[c]);
        c = nvtx;
        ++fan_copies;
      }
    }
  }
  r.vertices_split = fan_copies;
  if (fan_copies)
    r.repairs.push_back("split non-manifold edges/vertices: " + std::to_string(fan_copies) +
                        " vertices duplicated (appended after the input's)");
  if (detached)
    r.repairs.push_back("detached " + std::to_string(detached) +
                        " triangles from edges shared by more than two triangles");

  // (6): orientation, by breadth-first search over paired edges from the lowest triangle
  // of each component; a neighbour that traverses the shared edge in the same direction is
  // flipped. Closed components with negative volume are then turned inside out, so that
  // normals point outward (curvature signs depend on it).
  {
    if (!mate_current) mate = PairEdges(mesh);
    const std::size_t nt = mesh.triangles.size();
    std::vector<std::uint32_t> comp(nt, kNone);
    std::vector<char> flip(nt, 0);
    std::vector<std::uint32_t> queue;
    bool inconsistent = false;
    std::size_t flipped = 0;
    std::uint32_t ncomp = 0;
    for (std::uint32_t seed = 0; seed < nt; ++seed) {
      if (comp[seed] != kNone) continue;
      queue.assign(1, seed);
      comp[seed] = ncomp;
      std::vector<std::uint32_t> members;
      bool has_boundary = false;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const std::uint32_t t = queue[qi];
        members.push_back(t);
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t m = mate[t * 3 + k];
          if (m == kNone) {
            has_boundary = true;
            continue;
          }
          const std::uint32_t u = m / 3;
          const Tri& a = mesh.triangles[t];
          const Tri& b = mesh.triangles[u];
          // Same direction when a's edge (k, k+1) equals b's edge (m%3, m%3+1).
          const bool same = a[k] == b[m % 3];
          const bool want_flip_u = same != static_cast<bool>(flip[t]);
          if (comp[u] == kNone) {
            comp[u] = ncomp;
            flip[u] = want_flip_u;
            queue.push_back(u);
          } else if (static_cast<bool>(flip[u]) != want_flip_u) {
            inconsistent = true;  // non-orientable (Möbius-like): keep as it is
          }
        }
      }
      bool outward_flip = false;
      if (!has_boundary) {
        double vol = 0;
        for (auto t : members) {
          const Tri& tr = mesh.triangles[t];
          double v = mesh.positions[tr[0]].dot(mesh.positions[tr[1]].cross(mesh.positions[tr[2]]));
          vol += flip[t] ? -v : v;
        }
        outward_flip = vol < 0;
      }
      for (auto t : members) {
        if (static_cast<bool>(flip[t]) != outward_flip) {
          std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
          ++flipped;
        }
      }
      ++ncomp;
    }
    r.triangles_flipped = flipped;
    ReportFlipped(r);
    if (inconsistent)
      r.repairs.push_back("warning: a component is not orientable; its winding was left mixed");
  }
  return Status::Ok();
}

}  // namespace st
