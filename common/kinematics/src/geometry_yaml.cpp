// Geometry files (YAML), strictly validated: every key known, every number finite and in range,
// every mounting triangle closed over its cylinder's whole stroke. Errors name the file and key.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "bolter/kinematics/geometry.hpp"

namespace bolter::kinematics {
namespace {

constexpr std::array<std::string_view, kJointCount> kNames = {
    "boom_lift", "boom_swing", "boom_extend", "drill_tilt", "drill_swing", "drill_feed"};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw GeometryError(source_ + ": " + key + ": " + what);
  }

  void only(const YAML::Node& map, const std::set<std::string>& known,
            const std::string& where) const {
    if (!map.IsMap()) fail(where, "must be a mapping");
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(where, "a key that is not a name");
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(join(where, key), "unknown key (known here: " + list + ")");
      }
    }
  }

  YAML::Node child(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(join(where, key), "missing");
    return n;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v))
      fail(key, "must be a number (got '" + n.Scalar() + "')");
    if (!std::isfinite(v)) fail(key, "must be finite (got '" + n.Scalar() + "')");
    return v;
  }

  double number(const YAML::Node& map, const std::string& key, const std::string& where) const {
    return number(child(map, key, where), join(where, key));
  }

  double positive(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const double v = number(map, key, where);
    if (!(v > 0.0)) fail(join(where, key), "must be a positive length (got " + fmt(v) + ")");
    return v;
  }

  Eigen::Vector3d vector(const YAML::Node& map, const std::string& key,
                         const std::string& where) const {
    const YAML::Node n = child(map, key, where);
    const std::string k = join(where, key);
    if (!n.IsSequence() || n.size() != 3) fail(k, "must be a list of three numbers [x, y, z]");
    return {number(n[0], k + "[0]"), number(n[1], k + "[1]"), number(n[2], k + "[2]")};
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string fmt(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }

 private:
  std::string source_;
};

CylinderTriangle read_revolute(const Reader& r, const YAML::Node& n, const std::string& w) {
  r.only(n, {"base_arm_m", "rod_arm_m", "closed_length_m", "stroke_m", "direction", "reference"},
         w);
  CylinderTriangle t;
  t.base_arm_m = r.positive(n, "base_arm_m", w);
  t.rod_arm_m = r.positive(n, "rod_arm_m", w);
  t.closed_length_m = r.positive(n, "closed_length_m", w);
  t.stroke_m = r.positive(n, "stroke_m", w);
  t.direction = r.number(n, "direction", w);
  if (t.direction != 1.0 && t.direction != -1.0) {
    r.fail(w + ".direction", "must be 1 or -1 (got " + Reader::fmt(t.direction) + ")");
  }
  const YAML::Node ref = r.child(n, "reference", w);
  const std::string rw = w + ".reference";
  r.only(ref, {"extension_m", "angle_deg"}, rw);
  t.reference_extension_m = r.number(ref, "extension_m", rw);
  t.reference_angle_rad = r.number(ref, "angle_deg", rw) * std::numbers::pi / 180.0;
  if (t.reference_extension_m < 0.0 || t.reference_extension_m > t.stroke_m) {
    r.fail(rw + ".extension_m", "must be within the stroke [0, " + Reader::fmt(t.stroke_m) + "]");
  }
  // Closed over the whole stroke and never at a dead centre (gamma = 0 or pi, lever arm 0).
  const double lo = t.closed_length_m;
  const double hi = t.closed_length_m + t.stroke_m;
  const double a = t.base_arm_m;
  const double b = t.rod_arm_m;
  if (!(lo > std::abs(a - b))) {
    r.fail(w, "the mounting triangle cannot close: closed length " + Reader::fmt(lo) +
                  " m is not more than |base_arm_m - rod_arm_m| = " + Reader::fmt(std::abs(a - b)) +
                  " m");
  }
  if (!(hi < a + b)) {
    r.fail(w, "the mounting triangle cannot close: length at full stroke " + Reader::fmt(hi) +
                  " m is not less than base_arm_m + rod_arm_m = " + Reader::fmt(a + b) + " m");
  }
  return t;
}

CylinderTriangle read_prismatic(const Reader& r, const YAML::Node& n, const std::string& w) {
  r.only(n, {"stroke_m"}, w);
  CylinderTriangle t;
  t.stroke_m = r.positive(n, "stroke_m", w);
  return t;
}

// A boom's name as an arm's: 1..16 of [a-z0-9_], a letter first (common/transport's rule for
// the topic segment bolter/ARM/..., which this library cannot include: it has no DDS).
bool is_boom_name(const std::string& n) {
  if (n.empty() || n.size() > 16 || n[0] < 'a' || n[0] > 'z') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::vector<BoomPlacement> read_booms(const Reader& r, const YAML::Node& booms) {
  if (!booms) return {{"right", false, std::nullopt}, {"left", true, std::nullopt}};
  if (!booms.IsMap() || booms.size() == 0)
    r.fail("booms", "must be a mapping of at least one boom name to its placement");
  std::vector<BoomPlacement> out;
  for (const auto& kv : booms) {
    const std::string name = kv.first.IsScalar() ? kv.first.as<std::string>() : std::string{};
    if (!is_boom_name(name))
      r.fail("booms",
             "'" + name + "' is not a boom's name (1..16 of a-z, 0-9 and _, a letter first)");
    const std::string w = "booms." + name;
    for (const auto& b : out)
      if (b.name == name) r.fail(w, "named twice");
    BoomPlacement p{name, false, std::nullopt};
    const YAML::Node n = kv.second;
    if (n.IsNull()) {
      out.push_back(std::move(p));
      continue;
    }
    r.only(n, {"mirror", "swing_pivot_m"}, w);
    if (const YAML::Node m = n["mirror"]) {
      if (!m.IsScalar() || (m.Scalar() != "true" && m.Scalar() != "false"))
        r.fail(w + ".mirror", "must be true or false");
      p.mirror = m.Scalar() == "true";
    }
    if (n["swing_pivot_m"]) p.swing_pivot_m = r.vector(n, "swing_pivot_m", w);
    out.push_back(std::move(p));
  }
  return out;
}

Geometry parse(const YAML::Node& root, const std::string& source) {
  const Reader r(source);
  r.only(root, {"version", "description", "base", "boom", "feed", "joints", "booms"}, "");
  if (r.number(root, "version", "") != 1.0) r.fail("version", "must be 1");
  Geometry g;
  g.source = source;

  const YAML::Node base = r.child(root, "base", "");
  r.only(base, {"swing_pivot_m", "lift_pivot_m"}, "base");
  g.swing_pivot_m = r.vector(base, "swing_pivot_m", "base");
  g.lift_pivot_m = r.vector(base, "lift_pivot_m", "base");

  const YAML::Node boom = r.child(root, "boom", "");
  r.only(boom, {"length_m"}, "boom");
  g.boom_length_m = r.positive(boom, "length_m", "boom");

  const YAML::Node joints = r.child(root, "joints", "");
  std::set<std::string> names(kNames.begin(), kNames.end());
  r.only(joints, names, "joints");
  for (int i = 0; i < kJointCount; ++i) {
    const std::string name(kNames[static_cast<std::size_t>(i)]);
    const YAML::Node n = r.child(joints, name, "joints");
    g.joints[static_cast<std::size_t>(i)] = is_revolute(i) ? read_revolute(r, n, "joints." + name)
                                                           : read_prismatic(r, n, "joints." + name);
  }

  const YAML::Node feed = r.child(root, "feed", "");
  r.only(feed, {"bit_offset_m", "positioning_extension_m"}, "feed");
  g.bit_offset_m = r.vector(feed, "bit_offset_m", "feed");
  g.positioning_feed_extension_m = r.number(feed, "positioning_extension_m", "feed");
  const double feed_stroke = g.joints[kDrillFeed].stroke_m;
  if (g.positioning_feed_extension_m < 0.0 || g.positioning_feed_extension_m > feed_stroke) {
    r.fail("feed.positioning_extension_m",
           "must be within drill_feed's stroke [0, " + Reader::fmt(feed_stroke) + "]");
  }
  g.booms = read_booms(r, root["booms"]);
  return g;
}

}  // namespace

std::string_view joint_name(int index) { return kNames.at(static_cast<std::size_t>(index)); }

bool is_revolute(int index) { return index != kBoomExtend && index != kDrillFeed; }

Geometry parse_geometry(std::string_view yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw GeometryError(source + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw GeometryError(source + ": a geometry file must be a YAML mapping");
  try {
    return parse(root, source);
  } catch (const YAML::Exception& e) {
    throw GeometryError(source + ": malformed geometry file: " + e.what());
  }
}

Geometry load_geometry(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw GeometryError(path + ": cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_geometry(text.str(), path);
}

}  // namespace bolter::kinematics
