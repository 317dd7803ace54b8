// Bolting plan files (YAML), strictly validated; errors name the file and line.
#include "bolter/bolting/plan.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace bolter::bolting {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw PlanError(fmt::format("{}:{}: {}", source_, line(at), what));
  }
  static int line(const YAML::Node& n) { return n.Mark().line + 1; }

  void only(const YAML::Node& map, const std::set<std::string>& known,
            const std::string& where) const {
    if (!map.IsMap()) fail(map, fmt::format("{}: must be a mapping", where));
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
        fail(kv.first, fmt::format("{}: unknown key '{}' (known here: {})", where, key, list));
      }
    }
  }
  YAML::Node child(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, fmt::format("{}.{}: missing", where, key));
    return n;
  }
  double number(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const YAML::Node n = child(map, key, where);
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
      fail(n, fmt::format("{}.{}: must be a number (got '{}')", where, key,
                          n.IsScalar() ? n.Scalar() : std::string("not a scalar")));
    if (!std::isfinite(v)) fail(n, fmt::format("{}.{}: must be finite", where, key));
    return v;
  }
  double in_range(const YAML::Node& map, const std::string& key, const std::string& where,
                  double lo, double hi) const {
    const double v = number(map, key, where);
    if (!(v >= lo && v <= hi))
      fail(map[key], fmt::format("{}.{}: {} is outside [{}, {}]", where, key, v, lo, hi));
    return v;
  }
  double optional(const YAML::Node& map, const std::string& key, const std::string& where,
                  double lo, double hi, double fallback) const {
    return map[key] ? in_range(map, key, where, lo, hi) : fallback;
  }
  int count(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const double v = in_range(map, key, where, 1, 100);
    if (v != std::floor(v))
      fail(map[key], fmt::format("{}.{}: must be a whole number", where, key));
    return static_cast<int>(v);
  }
  std::string word(const YAML::Node& map, const std::string& key, const std::string& where,
                   const std::set<std::string>& allowed) const {
    const YAML::Node n = child(map, key, where);
    if (!n.IsScalar() || !allowed.count(n.Scalar())) {
      std::string list;
      for (const auto& k : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
      fail(n, fmt::format("{}.{}: '{}' is not one of {}", where, key,
                          n.IsScalar() ? n.Scalar() : std::string("?"), list));
    }
    return n.Scalar();
  }

 private:
  std::string source_;
};

// The axis of a hole leaning `towards` a side by 90 deg - angle_to_roof, roadway frame.
Eigen::Vector3d axis(double angle_to_roof_deg, const std::string& towards) {
  const double lean = (90.0 - angle_to_roof_deg) * kDeg;
  const double s = std::sin(lean), c = std::cos(lean);
  if (towards == "right_rib") return {0.0, -s, c};
  if (towards == "left_rib") return {0.0, s, c};
  if (towards == "face") return {s, 0.0, c};
  if (towards == "outby") return {-s, 0.0, c};
  return {0.0, 0.0, 1.0};
}

}  // namespace

Plan parse_plan(std::string_view yaml_text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw PlanError(fmt::format("{}:{}: not YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw PlanError(fmt::format("{}:1: a bolting plan is a mapping", source));
  r.only(root,
         {"version", "description", "boom", "roadway", "machine", "drilling", "pattern", "holes"},
         "plan");
  if (r.number(root, "version", "plan") != 1.0)
    r.fail(root["version"], "plan.version: only version 1 is known");
  Plan p;
  p.source = source;
  // The boom that drills it, right or left: the machine geometry file's boom of that name
  // (boom-geometry.yaml's `booms:`). The console and the launcher hold it against the boom they
  // run the plan on.
  p.boom = r.word(root, "boom", "plan", {"right", "left"});

  const YAML::Node road = r.child(root, "roadway", "plan");
  r.only(road, {"width_m", "height_m"}, "roadway");
  p.width_m = r.in_range(road, "width_m", "roadway", 1.0, 20.0);
  p.height_m = r.in_range(road, "height_m", "roadway", 1.0, 10.0);

  const YAML::Node mach = r.child(root, "machine", "plan");
  r.only(mach, {"along_m", "across_m", "heading_deg"}, "machine");
  p.along_m = r.in_range(mach, "along_m", "machine", -1000.0, 1000.0);
  p.across_m = r.in_range(mach, "across_m", "machine", -p.width_m / 2, p.width_m / 2);
  p.heading_deg = r.in_range(mach, "heading_deg", "machine", -45.0, 45.0);

  const YAML::Node dr = r.child(root, "drilling", "plan");
  r.only(dr, {"standoff_m", "depth_m"}, "drilling");
  p.standoff_m = r.in_range(dr, "standoff_m", "drilling", 0.0, 1.0);
  p.depth_m = r.in_range(dr, "depth_m", "drilling", 0.01, 3.0);

  const double psi = p.heading_deg * kDeg;
  const Eigen::Matrix3d to_machine =
      Eigen::AngleAxisd(-psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d origin(p.along_m, p.across_m, 0.0);
  auto add = [&](const YAML::Node& at, std::string label, double along, double across,
                 const Eigen::Vector3d& d, bool rib) {
    if (std::abs(across) >= p.width_m / 2)
      r.fail(at, fmt::format("{}: the collar {} m across is not inside the roadway (ribs at "
                             "+-{} m)",
                             label, across, p.width_m / 2));
    Hole h;
    h.number = static_cast<int>(p.holes.size()) + 1;
    h.line = Reader::line(at);
    h.label = std::move(label);
    h.collar_roadway = {along, across, p.height_m};
    h.direction_roadway = d;
    h.collar_m = to_machine * (h.collar_roadway - origin);
    h.direction_m = (to_machine * d).normalized();
    h.standoff_m = h.collar_m - p.standoff_m * h.direction_m;
    h.rib_hole = rib;
    p.holes.push_back(std::move(h));
  };

  if (const YAML::Node pat = root["pattern"]) {
    r.only(pat, {"rows", "across", "angle_to_roof_deg", "rib_holes"}, "pattern");
    const YAML::Node rows = r.child(pat, "rows", "pattern");
    r.only(rows, {"count", "first_along_m", "spacing_m"}, "pattern.rows");
    const int nr = r.count(rows, "count", "pattern.rows");
    const double a0 = r.number(rows, "first_along_m", "pattern.rows");
    const double da = r.in_range(rows, "spacing_m", "pattern.rows", 0.1, 10.0);
    const YAML::Node ac = r.child(pat, "across", "pattern");
    r.only(ac, {"count", "first_m", "spacing_m"}, "pattern.across");
    const int nc = r.count(ac, "count", "pattern.across");
    const double c0 = r.number(ac, "first_m", "pattern.across");
    const double dc = r.in_range(ac, "spacing_m", "pattern.across", -10.0, 10.0);
    if (nc > 1 && std::abs(dc) < 0.1)
      r.fail(ac["spacing_m"], "pattern.across.spacing_m: holes closer than 0.1 m");
    const double roof_angle = r.optional(pat, "angle_to_roof_deg", "pattern", 45.0, 90.0, 90.0);
    // The rib holes: each row's hole nearest the named rib leans towards it.
    std::string rib_side = "none";
    double rib_angle = roof_angle;
    if (const YAML::Node rib = pat["rib_holes"]) {
      r.only(rib, {"side", "angle_to_roof_deg"}, "pattern.rib_holes");
      rib_side = r.word(rib, "side", "pattern.rib_holes", {"right", "left", "both", "none"});
      rib_angle = r.in_range(rib, "angle_to_roof_deg", "pattern.rib_holes", 45.0, 90.0);
    }
    for (int i = 0; i < nr; ++i) {
      for (int j = 0; j < nc; ++j) {
        const double across = c0 + j * dc;
        const double lo = std::min(c0, c0 + (nc - 1) * dc), hi = std::max(c0, c0 + (nc - 1) * dc);
        const bool right = (rib_side == "right" || rib_side == "both") && across == lo;
        const bool left = (rib_side == "left" || rib_side == "both") && across == hi && !right;
        const Eigen::Vector3d d = right  ? axis(rib_angle, "right_rib")
                                  : left ? axis(rib_angle, "left_rib")
                                         : axis(roof_angle, across < 0 ? "right_rib" : "left_rib");
        add(ac, fmt::format("row {} hole {}", i + 1, j + 1), a0 + i * da, across, d, right || left);
      }
    }
  }
  if (const YAML::Node list = root["holes"]) {
    if (!list.IsSequence()) r.fail(list, "holes: must be a list of holes");
    for (const YAML::Node& h : list) {
      const std::string where = fmt::format("holes[{}]", p.holes.size());
      r.only(h, {"along_m", "across_m", "angle_to_roof_deg", "towards"}, where);
      const double along = r.number(h, "along_m", where);
      const double across = r.number(h, "across_m", where);
      const double angle = r.optional(h, "angle_to_roof_deg", where, 45.0, 90.0, 90.0);
      const std::string towards =
          h["towards"] ? r.word(h, "towards", where, {"right_rib", "left_rib", "face", "outby"})
                       : std::string("right_rib");
      if (angle < 90.0 && !h["towards"])
        r.fail(h, fmt::format("{}: a hole at {} deg to the roof needs 'towards' (right_rib, "
                              "left_rib, face, outby)",
                              where, angle));
      add(h, fmt::format("hole {}", p.holes.size() + 1), along, across, axis(angle, towards),
          false);
    }
  }
  if (p.holes.empty()) r.fail(root, "plan: no holes (give a pattern, a holes list or both)");
  return p;
}

Plan load_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PlanError(fmt::format("{}: cannot open the bolting plan", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_plan(ss.str(), path);
}

std::vector<kinematics::Extensions> check(const Plan& plan, const kinematics::Boom& boom,
                                          const std::optional<kinematics::Extensions>& seed) {
  std::vector<kinematics::Extensions> out;
  kinematics::IkOptions opt;
  opt.seed = seed;
  const double feed0 = boom.geometry().positioning_feed_extension_m;
  const double feed_max = boom.limits()[kinematics::kDrillFeed].max_m;
  for (const Hole& h : plan.holes) {
    const kinematics::IkResult ik = boom.inverse(h.standoff_m, h.direction_m, opt);
    const Eigen::Vector3d& s = h.standoff_m;
    if (ik.status != kinematics::IkStatus::kOk)
      throw PlanError(fmt::format(
          "{}:{}: hole {} ({}) is outside the workspace: its standoff point {:.3f} {:.3f} {:.3f} "
          "m (machine frame) is {}: {}",
          plan.source, h.line, h.number, h.label, s.x(), s.y(), s.z(),
          kinematics::to_string(ik.status), ik.reason));
    if (feed0 + plan.feed_travel_m() > feed_max + 1e-12)
      throw PlanError(fmt::format(
          "{}:{}: hole {} ({}): the feed would travel {} m (standoff + depth) from {} m to {} m, "
          "beyond its limit {} m",
          plan.source, h.line, h.number, h.label, plan.feed_travel_m(), feed0,
          feed0 + plan.feed_travel_m(), feed_max));
    out.push_back(ik.extensions);
    opt.seed = ik.extensions;
  }
  return out;
}

}  // namespace bolter::bolting
