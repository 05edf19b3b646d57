#pragma once
// Readers for the reference ("oracle") data in ../shared/oracle/ (README there: trimesh2
// curvature and rtsc 1.6 apparent ridges for the eight shared meshes), and the geometric
// comparison of two sets of line segments that the ridge tests use.
//
// All files are gzip (read with zlib). Values are kept as the files give them (float32
// printed with %.9g, read back into double exactly).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace st::test {

// The eight shared meshes the oracle covers.
const std::vector<std::string>& OracleMeshNames();

// The whole gzip file decompressed; nullopt when it cannot be read or is not valid gzip.
std::optional<std::string> ReadGzip(const std::filesystem::path& path);

// NAME.curv.csv.gz: one row per vertex.
struct OracleCurvature {
  std::vector<Eigen::Vector3d> normal, d1, d2;
  std::vector<double> k1, k2, area;
  std::vector<Eigen::Vector4d> dcurv;
  std::size_t size() const { return k1.size(); }
};
std::optional<OracleCurvature> ReadOracleCurvature(const std::filesystem::path& path);

// views/NAME.json.
struct OracleView {
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), eye = Eigen::Vector3d::Zero();
  double radius = 0, feature_size = 0, ar_threshold = 0;
};
std::optional<OracleView> ReadOracleView(const std::filesystem::path& path);

// NAME.ridges.csv.gz: one row per segment.
struct OracleSegment {
  std::array<std::uint32_t, 3> tri{};
  bool to_center = false;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double s0 = 0, s1 = 0;
};
std::optional<std::vector<OracleSegment>> ReadOracleRidges(const std::filesystem::path& path);

// A plain segment for the comparison below.
struct Segment3 {
  Eigen::Vector3d a, b;
};

// Precision and recall of `found` against `reference`: each set is sampled every `step`
// along its segments (both endpoints and interior points; a segment shorter than `step` gives
// its endpoints and midpoint); precision = share of `found`'s samples within `tolerance` of
// some reference segment, recall = share of `reference`'s samples within `tolerance` of some
// found segment. Empty sets: precision (recall) of nothing is 1. Uniform-grid search.
struct MatchScore {
  double precision = 1, recall = 1;
  std::size_t found_samples = 0, reference_samples = 0;
};
MatchScore MatchSegments(const std::vector<Segment3>& found,
                         const std::vector<Segment3>& reference, double step, double tolerance);

}  // namespace st::test
