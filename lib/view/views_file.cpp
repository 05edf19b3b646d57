#include "view/views_file.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "core/atomic_file.h"

namespace st {
namespace {

using nlohmann::json;

std::string TypeName(const json& j) {
  return j.type_name();
}

struct Parser {
  const std::string& source;
  std::vector<std::string>& warnings;

  Status Error(const std::string& where, const std::string& what, const std::string& fix) const {
    return InvalidInput(source + ": " + where + ": " + what + "; " + fix);
  }

  Status Number(const json& obj, const std::string& key, const std::string& where, double& out,
                bool required) const {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required)
        return Error(where, "missing field \"" + key + "\"", "add it (see docs/views.md)");
      return Status::Ok();
    }
    if (!it->is_number())
      return Error(where + "." + key, "expected a number, got " + TypeName(*it),
                   "write a plain JSON number");
    out = it->get<double>();
    if (!std::isfinite(out))
      return Error(where + "." + key, "number is not finite", "use a finite value");
    return Status::Ok();
  }

  Status Vec3(const json& obj, const std::string& key, const std::string& where,
              Eigen::Vector3d& out, bool required) const {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required)
        return Error(where, "missing field \"" + key + "\"",
                     "add it as an array of 3 numbers, e.g. [0, 0, 3]");
      return Status::Ok();
    }
    if (!it->is_array() || it->size() != 3)
      return Error(
          where + "." + key,
          "expected an array of 3 numbers, got " +
              (it->is_array() ? "an array of " + std::to_string(it->size()) : TypeName(*it)),
          "write it as [x, y, z]");
    for (int i = 0; i < 3; ++i) {
      const json& e = (*it)[i];
      if (!e.is_number())
        return Error(where + "." + key + "[" + std::to_string(i) + "]",
                     "expected a number, got " + TypeName(e), "write it as [x, y, z]");
      out[i] = e.get<double>();
      if (!std::isfinite(out[i]))
        return Error(where + "." + key + "[" + std::to_string(i) + "]", "number is not finite",
                     "use finite coordinates");
    }
    return Status::Ok();
  }

  // `"animation": "Walk"` or a non-negative integer index.
  Status Animation(const json& obj, const std::string& where,
                   std::optional<AnimationRef>& out) const {
    auto it = obj.find("animation");
    if (it == obj.end()) return Status::Ok();
    AnimationRef ref;
    if (it->is_string()) {
      ref.name = it->get<std::string>();
      if (ref.name.empty())
        return Error(where + ".animation", "is an empty name",
                     "give the animation's name or its index in the asset");
    } else if (it->is_number_integer() && it->get<long long>() >= 0 &&
               it->get<long long>() <= 1000000) {
      ref.index = static_cast<int>(it->get<long long>());
    } else {
      return Error(where + ".animation",
                   "expected an animation name or a non-negative integer index, got " +
                       (it->is_number() ? it->dump() : TypeName(*it)),
                   "write \"animation\": \"Walk\" or \"animation\": 0");
    }
    out = ref;
    return Status::Ok();
  }

  void WarnUnknown(const json& obj, const std::set<std::string>& known,
                   const std::string& where) const {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!known.count(it.key()))
        warnings.push_back(source + ": " + where + ": unknown field \"" + it.key() + "\" ignored");
  }
};

}  // namespace

Views DefaultViews(const Bounds& bounds) {
  Views v;
  const double r = bounds.radius() > 0 ? bounds.radius() : 1.0;
  v.ipd = 0.06 * r;
  Keyframe k;
  k.target = bounds.center();
  k.eye = k.target + Eigen::Vector3d(0, 0, r / std::sin(20.0 * std::numbers::pi / 180));
  k.up = Eigen::Vector3d::UnitY();
  k.fov_y_deg = 40.0;
  k.light = k.eye;
  v.keyframes.push_back(k);
  return v;
}

Result<Views> ParseViews(std::string_view text, const std::string& source, const Bounds& bounds) {
  // The JSON DOM takes up to ~64 bytes per input byte (measured on nested arrays): cap the
  // text so that a hostile file cannot ask for gigabytes (issue 11, docs/robustness.md).
  if (text.size() > kMaxViewsFileBytes)
    return InvalidInput(source + ": " + std::to_string(text.size()) +
                        " bytes, larger than any views file (limit " +
                        std::to_string(kMaxViewsFileBytes) + " bytes): is this the right file?");
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // Turn the byte offset into a line and column for the message.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    return InvalidInput(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                        ": not valid JSON (" + e.what() + "); fix the syntax");
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    return InvalidInput(source + ": " + e.what() + "; numbers must be finite doubles");
  }
  Views v = DefaultViews(bounds);
  v.keyframes.clear();
  Parser p{source, v.warnings};
  if (!root.is_object())
    return p.Error("top level", "expected a JSON object, got " + TypeName(root),
                   "write { \"keyframes\": [ ... ] }");
  p.WarnUnknown(root, {"ipd", "convergence", "keyframes", "camera"}, "top level");
  if (Status s = p.Number(root, "ipd", "top level", v.ipd, false); !s.ok()) return s;
  if (v.ipd < 0) return p.Error("ipd", "is negative", "give the eye distance in world units, >= 0");
  if (root.contains("convergence")) {
    double c = 0;
    if (Status s = p.Number(root, "convergence", "top level", c, true); !s.ok()) return s;
    if (c <= 0)
      return p.Error("convergence", "must be > 0 (distance to the zero-disparity plane)",
                     "give a positive distance in world units, or omit it");
    v.convergence = c;
  }
  // A camera given once for every keyframe that has none of its own (field by field).
  static const json kNoCamera = json::object();
  const json* camera = &kNoCamera;
  if (auto c = root.find("camera"); c != root.end()) {
    if (!c->is_object())
      return p.Error("camera", "expected an object, got " + TypeName(*c),
                     "write \"camera\": { \"eye\": [...], \"target\": [...] }");
    p.WarnUnknown(*c, {"eye", "target", "up", "fov_y_deg"}, "camera");
    camera = &*c;
  }
  auto kfs = root.find("keyframes");
  if (kfs == root.end())
    return p.Error("top level", "missing field \"keyframes\"",
                   "add \"keyframes\": [ { \"eye\": [...], \"target\": [...] } ]");
  if (!kfs->is_array() || kfs->empty())
    return p.Error("keyframes",
                   "expected a non-empty array, got " +
                       (kfs->is_array() ? std::string("an empty array") : TypeName(*kfs)),
                   "list at least one keyframe");
  for (std::size_t i = 0; i < kfs->size(); ++i) {
    const json& kj = (*kfs)[i];
    const std::string where = "keyframes[" + std::to_string(i) + "]";
    if (!kj.is_object())
      return p.Error(where, "expected an object, got " + TypeName(kj),
                     "write { \"eye\": [...], \"target\": [...] }");
    p.WarnUnknown(kj, {"time", "eye", "target", "up", "fov_y_deg", "light", "animation"}, where);
    Keyframe k;
    k.time = 0;
    if (Status s = p.Number(kj, "time", where, k.time, kfs->size() > 1); !s.ok()) return s;
    // Each camera field from the keyframe, else from the top-level camera.
    auto from = [&](const char* key) -> std::pair<const json*, std::string> {
      if (kj.contains(key) || !camera->contains(key)) return {&kj, where};
      return {camera, "camera"};
    };
    for (const char* key : {"eye", "target", "up"}) {
      auto [obj, at] = from(key);
      Eigen::Vector3d& out = key[0] == 'e' ? k.eye : key[0] == 't' ? k.target : k.up;
      if (Status s = p.Vec3(*obj, key, at, out, key[0] != 'u'); !s.ok()) return s;
    }
    {
      auto [obj, at] = from("fov_y_deg");
      if (Status s = p.Number(*obj, "fov_y_deg", at, k.fov_y_deg, false); !s.ok()) return s;
    }
    if (Status s = p.Animation(kj, where, k.animation); !s.ok()) return s;
    k.light = k.eye;
    if (Status s = p.Vec3(kj, "light", where, k.light, false); !s.ok()) return s;

    const Eigen::Vector3d dir = k.target - k.eye;
    const double scale = std::max({k.eye.norm(), k.target.norm(), 1e-300});
    if (dir.norm() <= 1e-12 * scale)
      return p.Error(where, "eye and target are the same point",
                     "move the target to where the camera should look");
    if (k.up.norm() == 0)
      return p.Error(where + ".up", "is the zero vector", "give the camera's up direction");
    if (dir.normalized().cross(k.up.normalized()).norm() < 1e-6)
      return p.Error(where + ".up", "is parallel to the view direction (target − eye)",
                     "choose an up vector that is not along the view direction");
    if (!(k.fov_y_deg > 0 && k.fov_y_deg < 180))
      return p.Error(where + ".fov_y_deg",
                     "is " + std::to_string(k.fov_y_deg) + ", outside (0, 180) degrees",
                     "give the vertical field of view in degrees, e.g. 40");
    if (i > 0 && !(k.time > v.keyframes.back().time))
      return p.Error(where + ".time",
                     "is " + std::to_string(k.time) +
                         ", not greater than the previous keyframe's " +
                         std::to_string(v.keyframes.back().time),
                     "list keyframes in strictly increasing time");
    v.keyframes.push_back(k);
  }
  return v;
}

Result<Views> LoadViews(const std::filesystem::path& path, const Bounds& bounds) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxViewsFileBytes)  // refused before reading it
    return InvalidInput(path.string() + ": " + std::to_string(size) +
                        " bytes, larger than any views file (limit " +
                        std::to_string(kMaxViewsFileBytes) + " bytes): is this the right file?");
  Result<std::string> text = ReadFileBytes(path);
  if (!text.ok()) return text.status();
  return ParseViews(*text, path.string(), bounds);
}

StereoRig MakeStereoRig(const Views& views, std::size_t k, const Bounds& bounds) {
  const Keyframe& kf = views.keyframes.at(k);
  StereoRig rig;
  rig.center = MakeCamera(kf, bounds);
  rig.ipd = views.ipd;
  rig.convergence = views.convergence ? *views.convergence : (kf.target - kf.eye).norm();
  return rig;
}

}  // namespace st
