#include "light/light_report.h"

namespace st {
namespace {
nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}
}  // namespace

nlohmann::json LightSolutionToJson(const LightSolution& s, double time, bool trace) {
  nlohmann::json j;
  j["time"] = time;
  j["solver"] = s.solver;
  j["iterations"] = s.iterations;
  j["evaluations"] = s.evaluations;
  j["light_initial"] = Vec(s.light_initial);
  j["light"] = Vec(s.light);
  j["light_last"] = Vec(s.light_last);
  nlohmann::json segs = nlohmann::json::array();
  for (std::size_t i = 0; i < s.segments.size(); ++i)
    segs.push_back({{"id", i},
                    {"pixels", s.segments[i].pixels},
                    {"ratio_initial", s.segments[i].ratio_initial},
                    {"ratio", s.segments[i].ratio}});
  j["segments"] = std::move(segs);
  j["in_range_initial"] = s.in_range_initial;
  j["in_range"] = s.in_range;
  j["in_range_last"] = s.in_range_last;
  if (trace) {
    nlohmann::json t = nlohmann::json::array();
    for (std::size_t i = 0; i < s.trace.size(); ++i)
      t.push_back({{"light", Vec(s.trace_light[i])}, {"ratios", s.trace[i]}});
    j["trace"] = std::move(t);
  }
  return j;
}

}  // namespace st
