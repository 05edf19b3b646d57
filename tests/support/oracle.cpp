#include "support/oracle.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>
#include <unordered_map>

#include "support/test_util.h"

namespace st::test {

const std::vector<std::string>& OracleMeshNames() {
  static const std::vector<std::string> names = {
      "fandisk", "homer",          "knot1",          "kuka-kr16-robot",
      "spot",    "stanford-bunny", "stanford-dragon-res2", "steins-asteroid"};
  return names;
}

std::optional<std::string> ReadGzip(const std::filesystem::path& path) {
  gzFile f = gzopen(path.string().c_str(), "rb");
  if (!f) return std::nullopt;
  gzbuffer(f, 1 << 17);
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const int n = gzread(f, buf, sizeof buf);
    if (n < 0) {
      gzclose(f);
      return std::nullopt;
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  const bool ok = gzclose(f) == Z_OK;
  if (!ok) return std::nullopt;
  return out;
}

namespace {

// Splits `text` into lines, skips the header, and parses each line into exactly `n`
// comma-separated numbers. False on any malformed line.
bool ParseCsv(std::string_view text, std::size_t n, std::vector<double>& values,
              std::size_t& rows) {
  rows = 0;
  std::size_t pos = text.find('\n');
  if (pos == std::string_view::npos) return false;
  ++pos;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const char* p = line.data();
    const char* e = line.data() + line.size();
    for (std::size_t i = 0; i < n; ++i) {
      double v = 0;
      const auto r = std::from_chars(p, e, v);
      if (r.ec != std::errc()) return false;
      values.push_back(v);
      p = r.ptr;
      if (i + 1 < n) {
        if (p == e || *p != ',') return false;
        ++p;
      }
    }
    if (p != e) return false;
    ++rows;
  }
  return true;
}

}  // namespace

std::optional<OracleCurvature> ReadOracleCurvature(const std::filesystem::path& path) {
  const auto text = ReadGzip(path);
  if (!text) return std::nullopt;
  constexpr std::size_t kCols = 17;
  std::vector<double> v;
  std::size_t rows = 0;
  if (!ParseCsv(*text, kCols, v, rows)) return std::nullopt;
  OracleCurvature c;
  c.normal.resize(rows);
  c.d1.resize(rows);
  c.d2.resize(rows);
  c.k1.resize(rows);
  c.k2.resize(rows);
  c.area.resize(rows);
  c.dcurv.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const double* x = &v[r * kCols];
    if (x[0] != static_cast<double>(r)) return std::nullopt;
    c.normal[r] = {x[1], x[2], x[3]};
    c.k1[r] = x[4];
    c.k2[r] = x[5];
    c.d1[r] = {x[6], x[7], x[8]};
    c.d2[r] = {x[9], x[10], x[11]};
    c.dcurv[r] = {x[12], x[13], x[14], x[15]};
    c.area[r] = x[16];
  }
  return c;
}

std::optional<OracleView> ReadOracleView(const std::filesystem::path& path) {
  const std::string text = ReadAll(path);
  if (text.empty()) return std::nullopt;
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  try {
    OracleView v;
    for (int i = 0; i < 3; ++i) {
      v.center[i] = j.at("center").at(i).get<double>();
      v.eye[i] = j.at("eye").at(i).get<double>();
    }
    v.radius = j.at("radius").get<double>();
    v.feature_size = j.at("feature_size").get<double>();
    v.ar_threshold = j.at("ar_threshold").get<double>();
    return v;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::optional<std::vector<OracleSegment>> ReadOracleRidges(const std::filesystem::path& path) {
  const auto text = ReadGzip(path);
  if (!text) return std::nullopt;
  constexpr std::size_t kCols = 12;
  std::vector<double> v;
  std::size_t rows = 0;
  if (!ParseCsv(*text, kCols, v, rows)) return std::nullopt;
  std::vector<OracleSegment> out(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const double* x = &v[r * kCols];
    OracleSegment& s = out[r];
    for (int k = 0; k < 3; ++k) s.tri[k] = static_cast<std::uint32_t>(x[k]);
    s.to_center = x[3] != 0;
    s.p0 = {x[4], x[5], x[6]};
    s.p1 = {x[7], x[8], x[9]};
    s.s0 = x[10];
    s.s1 = x[11];
  }
  return out;
}

namespace {

double PointSegmentDistance(const Eigen::Vector3d& p, const Segment3& s) {
  const Eigen::Vector3d d = s.b - s.a;
  const double l2 = d.squaredNorm();
  double t = l2 > 0 ? (p - s.a).dot(d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (s.a + t * d - p).norm();
}

void Sample(const std::vector<Segment3>& segs, double step, std::vector<Eigen::Vector3d>& out) {
  for (const Segment3& s : segs) {
    const double len = (s.b - s.a).norm();
    const int n = std::max(2, static_cast<int>(std::ceil(len / step)));
    for (int i = 0; i <= n; ++i) out.push_back(s.a + (s.b - s.a) * (static_cast<double>(i) / n));
  }
}

// Share of `points` within `tol` of some segment of `segs`.
double Covered(const std::vector<Eigen::Vector3d>& points, const std::vector<Segment3>& segs,
               double tol) {
  if (points.empty()) return 1.0;
  if (segs.empty()) return 0.0;
  const double cell = tol;
  auto key = [](long long x, long long y, long long z) {
    return (static_cast<std::uint64_t>(x & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(y & 0x1FFFFF) << 21) | static_cast<std::uint64_t>(z & 0x1FFFFF);
  };
  auto idx = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::uint32_t i = 0; i < segs.size(); ++i) {
    const Eigen::Vector3d lo = segs[i].a.cwiseMin(segs[i].b), hi = segs[i].a.cwiseMax(segs[i].b);
    for (long long x = idx(lo.x()); x <= idx(hi.x()); ++x)
      for (long long y = idx(lo.y()); y <= idx(hi.y()); ++y)
        for (long long z = idx(lo.z()); z <= idx(hi.z()); ++z) grid[key(x, y, z)].push_back(i);
  }
  std::size_t hit = 0;
  std::vector<std::uint32_t> seen;
  for (const Eigen::Vector3d& p : points) {
    bool found = false;
    const long long cx = idx(p.x()), cy = idx(p.y()), cz = idx(p.z());
    for (long long x = cx - 1; x <= cx + 1 && !found; ++x)
      for (long long y = cy - 1; y <= cy + 1 && !found; ++y)
        for (long long z = cz - 1; z <= cz + 1 && !found; ++z) {
          const auto it = grid.find(key(x, y, z));
          if (it == grid.end()) continue;
          for (std::uint32_t s : it->second)
            if (PointSegmentDistance(p, segs[s]) <= tol) {
              found = true;
              break;
            }
        }
    hit += found;
  }
  return static_cast<double>(hit) / static_cast<double>(points.size());
}

}  // namespace

MatchScore MatchSegments(const std::vector<Segment3>& found,
                         const std::vector<Segment3>& reference, double step, double tolerance) {
  std::vector<Eigen::Vector3d> fs, rs;
  Sample(found, step, fs);
  Sample(reference, step, rs);
  MatchScore m;
  m.found_samples = fs.size();
  m.reference_samples = rs.size();
  m.precision = Covered(fs, reference, tolerance);
  m.recall = Covered(rs, found, tolerance);
  return m;
}

}  // namespace st::test
