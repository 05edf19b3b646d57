// Stroke clustering (thesis §4.2.1, Listing 4.4) with a hash grid over open snake ends.
#include "lines/cluster_strokes.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace st {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Snake vertices; every node has at most two links, a snake end has exactly one.
struct Nodes {
  std::vector<Vector3d> p;
  std::vector<Vector2d> px;
  std::vector<char> valid;  // px is usable (in front of the eye)
  std::vector<double> s;
  std::vector<std::array<std::uint32_t, 2>> link;
  std::vector<std::uint32_t> other_end;  // for a snake end: the opposite end of its snake

  std::uint32_t Add(const Vector3d& pos, const Vector2d& pix, bool ok, double strength) {
    p.push_back(pos);
    px.push_back(pix);
    valid.push_back(ok);
    s.push_back(strength);
    link.push_back({kNone, kNone});
    other_end.push_back(kNone);
    return static_cast<std::uint32_t>(p.size() - 1);
  }
  void Link(std::uint32_t a, std::uint32_t b) {
    link[a][link[a][0] == kNone ? 0 : 1] = b;
    link[b][link[b][0] == kNone ? 0 : 1] = a;
  }
  int Degree(std::uint32_t a) const { return (link[a][0] != kNone) + (link[a][1] != kNone); }
};

class EndGrid {
 public:
  explicit EndGrid(double cell) : cell_(cell > 0 ? cell : 1.0) {}
  void Insert(std::uint32_t node, const Vector2d& px) { cells_[Key(Cell(px))].push_back(node); }
  void Remove(std::uint32_t node, const Vector2d& px) {
    auto it = cells_.find(Key(Cell(px)));
    assert(it != cells_.end());
    auto& v = it->second;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] == node) {
        v[i] = v.back();
        v.pop_back();
        return;
      }
    assert(false && "end not in grid");
  }
  // Nearest end within `radius` (ties: lower node index), other than `exclude`.
  std::uint32_t Nearest(const Vector2d& q, double radius, const Nodes& nodes,
                        std::uint32_t exclude) const {
    const auto c = Cell(q);
    std::uint32_t best = kNone;
    double best_d2 = radius * radius;
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        auto it = cells_.find(Key({c[0] + dx, c[1] + dy}));
        if (it == cells_.end()) continue;
        for (std::uint32_t n : it->second) {
          if (n == exclude) continue;
          const double d2 = (nodes.px[n] - q).squaredNorm();
          if (d2 < best_d2 || (d2 == best_d2 && (best == kNone || n < best))) {
            best = n;
            best_d2 = d2;
          }
        }
      }
    return best;
  }

 private:
  std::array<std::int64_t, 2> Cell(const Vector2d& px) const {
    return {static_cast<std::int64_t>(std::floor(px.x() / cell_)),
            static_cast<std::int64_t>(std::floor(px.y() / cell_))};
  }
  static std::uint64_t Key(const std::array<std::int64_t, 2>& c) {
    return (static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull) ^
           static_cast<std::uint64_t>(c[1]);
  }
  double cell_;
  // Hash collisions only merge cells: queries still check every candidate's distance.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// The snakes under construction: their nodes and the hash grid of their open, visible ends.
struct Snakes {
  Nodes nodes;
  EndGrid grid;
  double radius;

  std::uint32_t AddEnd(const Vector3d& p, const Vector2d& px, bool ok, double s) {
    const std::uint32_t n = nodes.Add(p, px, ok, s);
    if (ok) grid.Insert(n, px);
    return n;
  }
  void DropEnd(std::uint32_t n) {
    if (nodes.valid[n]) grid.Remove(n, nodes.px[n]);
    nodes.other_end[n] = kNone;
  }
};

// Listing 4.4's step for one segment with endpoints at pixels A and B (okA / okB: in front
// of the eye): a new snake, a snake grown at one end, a snake closed, or two snakes joined.
void JoinSegment(Snakes& sn, const RidgeSegment& seg, const Vector2d& A, bool okA,
                 const Vector2d& B, bool okB) {
  Nodes& nodes = sn.nodes;
  const double r = sn.radius;
  std::uint32_t ea = okA ? sn.grid.Nearest(A, r, nodes, kNone) : kNone;
  std::uint32_t eb = okB ? sn.grid.Nearest(B, r, nodes, kNone) : kNone;
  if (ea != kNone && ea == eb) {
    // Both endpoints want the same end: the closer one gets it.
    if ((nodes.px[ea] - A).squaredNorm() <= (nodes.px[ea] - B).squaredNorm())
      eb = sn.grid.Nearest(B, r, nodes, ea);
    else
      ea = sn.grid.Nearest(A, r, nodes, eb);
  }
  if (ea == kNone && eb == kNone) {
    const std::uint32_t a = sn.AddEnd(seg.p0, A, okA, seg.s0);
    const std::uint32_t b = sn.AddEnd(seg.p1, B, okB, seg.s1);
    nodes.Link(a, b);
    nodes.other_end[a] = b;
    nodes.other_end[b] = a;
  } else if (ea == kNone || eb == kNone) {
    // Grow the snake at end e by the segment's free endpoint.
    const bool at_a = ea != kNone;
    const std::uint32_t e = at_a ? ea : eb;
    const std::uint32_t far = nodes.other_end[e];
    sn.DropEnd(e);
    const std::uint32_t n =
        at_a ? sn.AddEnd(seg.p1, B, okB, seg.s1) : sn.AddEnd(seg.p0, A, okA, seg.s0);
    nodes.Link(e, n);
    nodes.other_end[far] = n;
    nodes.other_end[n] = far;
  } else if (nodes.other_end[ea] == eb) {
    // Head meets tail: a closed snake, out of every later join.
    nodes.Link(ea, eb);
    sn.DropEnd(ea);
    sn.DropEnd(eb);
  } else {
    // The segment joins two snakes (Fig. 4.9).
    const std::uint32_t fa = nodes.other_end[ea], fb = nodes.other_end[eb];
    nodes.Link(ea, eb);
    sn.DropEnd(ea);
    sn.DropEnd(eb);
    nodes.other_end[fa] = fb;
    nodes.other_end[fb] = fa;
  }
}

Nodes BuildSnakes(std::span<const RidgeSegment> segments, const StrokeOptions& o) {
  Snakes sn{Nodes{}, EndGrid(o.join_distance_px), o.join_distance_px};
  sn.nodes.p.reserve(segments.size() * 2);
  for (const RidgeSegment& seg : segments) {
    Vector2d A(0, 0), B(0, 0);
    const bool okA = ProjectToPixels(o.view_projection, o.width, o.height, seg.p0, A);
    const bool okB = ProjectToPixels(o.view_projection, o.width, o.height, seg.p1, B);
    JoinSegment(sn, seg, A, okA, B, okB);
  }
  return std::move(sn.nodes);
}

struct Chain {
  std::vector<std::uint32_t> nodes;
  bool closed = false;
};

// The snakes as node chains: open ones walked from their lower-index end, then the closed
// loops; returned in order of each chain's lowest node (creation order), independent of the
// walk.
std::vector<Chain> WalkChains(const Nodes& nodes) {
  const std::uint32_t nn = static_cast<std::uint32_t>(nodes.p.size());
  std::vector<char> visited(nn, 0);
  auto walk = [&](std::uint32_t start, bool closed) {
    Chain chain;
    chain.closed = closed;
    std::uint32_t prev = kNone, cur = start;
    while (cur != kNone && !visited[cur]) {
      visited[cur] = 1;
      chain.nodes.push_back(cur);
      const auto& l = nodes.link[cur];
      const std::uint32_t next = l[0] != prev ? l[0] : l[1];
      prev = cur;
      cur = next;
      if (cur != kNone && visited[cur]) break;
    }
    return chain;
  };
  std::vector<Chain> chains;
  for (std::uint32_t n = 0; n < nn; ++n)
    if (!visited[n] && nodes.Degree(n) == 1) chains.push_back(walk(n, false));
  for (std::uint32_t n = 0; n < nn; ++n)
    if (!visited[n]) chains.push_back(walk(n, true));
  std::vector<std::uint32_t> first(chains.size());
  for (std::size_t i = 0; i < chains.size(); ++i)
    first[i] = *std::min_element(chains[i].nodes.begin(), chains[i].nodes.end());
  std::vector<std::size_t> order(chains.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return first[a] < first[b]; });
  std::vector<Chain> sorted;
  sorted.reserve(chains.size());
  for (std::size_t i : order) sorted.push_back(std::move(chains[i]));
  return sorted;
}

// `iterations` passes of neighbour averaging (closed strokes wrap; open ones keep their ends).
void SmoothStroke(Stroke& st, int iterations, std::vector<Vector3d>& tmp) {
  const std::size_t m = st.points.size();
  for (int it = 0; it < iterations && m >= 3; ++it) {
    tmp = st.points;
    if (st.closed) {
      for (std::size_t i = 0; i < m; ++i)
        st.points[i] = 0.5 * (tmp[(i + m - 1) % m] + tmp[(i + 1) % m]);
    } else {
      for (std::size_t i = 1; i + 1 < m; ++i) st.points[i] = 0.5 * (tmp[i - 1] + tmp[i + 1]);
    }
  }
}

}  // namespace

StrokeSet ClusterStrokes(std::span<const RidgeSegment> segments, const StrokeOptions& o) {
  assert(o.join_distance_px >= 0 && o.smooth_iterations >= 0);
  const Nodes nodes = BuildSnakes(segments, o);
  StrokeSet out;
  std::vector<Vector3d> tmp;
  for (const Chain& chain : WalkChains(nodes)) {
    if (static_cast<int>(chain.nodes.size()) < o.min_vertices) {
      ++out.removed;
      continue;
    }
    Stroke st;
    st.closed = chain.closed;
    st.points.reserve(chain.nodes.size());
    for (std::uint32_t n : chain.nodes) {
      st.points.push_back(nodes.p[n]);
      st.strength.push_back(nodes.s[n]);
    }
    SmoothStroke(st, o.smooth_iterations, tmp);
    out.closed += st.closed;
    out.strokes.push_back(std::move(st));
  }
  return out;
}

}  // namespace st
