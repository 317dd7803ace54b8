// Parameter-file parsing and validation. See params.hpp for the schema.
//
// Each joint is parsed from a stack of layers (joints.N over defaults): a key is taken from the
// first layer that has it, a sub-map from every layer that has it, so every value, and every
// error, keeps the path where it was written.
#include "bolter/config/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <sstream>

namespace bolter::config {

namespace {

using controller::ControllerGains;
using controller::ControllerType;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
}

std::string join_path(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

// Shortest number of single-character edits between a and b (for "did you mean").
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// An interval for a number, with the text used in messages.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_closed = false;
  bool hi_closed = false;

  bool contains(double v) const {
    const bool lo_ok = lo_closed ? v >= lo : v > lo;
    const bool hi_ok = hi_closed ? v <= hi : v < hi;
    return lo_ok && hi_ok;
  }
  std::string describe() const {
    auto num = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    if (hi == kInf) return std::string(lo_closed ? ">= " : "> ") + num(lo);
    if (lo == -kInf) return std::string(hi_closed ? "<= " : "< ") + num(hi);
    return "in " + std::string(lo_closed ? "[" : "(") + num(lo) + ", " + num(hi) +
           (hi_closed ? "]" : ")");
  }
};

constexpr Range positive() { return Range{0.0, kInf, false, false}; }
constexpr Range non_negative() { return Range{0.0, kInf, true, false}; }
constexpr Range open(double lo, double hi) { return Range{lo, hi, false, false}; }
constexpr Range closed(double lo, double hi) { return Range{lo, hi, true, true}; }

class Ctx {
 public:
  explicit Ctx(std::string file) : file_(std::move(file)) {}

  // A problem with a value that is in the file: "file:line: path = value: problem".
  void error(const YAML::Node& node, const std::string& path, const std::string& problem) {
    std::string where = file_;
    if (node.IsDefined() && node.Mark().line >= 0) {
      where += ":" + std::to_string(node.Mark().line + 1);
    }
    std::string what = path;
    if (node.IsDefined() && node.IsScalar()) what += " = " + node.Scalar();
    add(where + ": " + what + ": " + problem);
  }
  // A problem with a key itself (unknown, duplicate): "file:line: path: problem".
  void key_error(const YAML::Node& key, const std::string& path, const std::string& problem) {
    std::string where = file_;
    if (key.Mark().line >= 0) where += ":" + std::to_string(key.Mark().line + 1);
    add(where + ": " + path + ": " + problem);
  }
  // A problem with no single value to point at (missing keys, cross-checks).
  void error(const std::string& path, const std::string& problem) {
    add(file_ + ": " + path + ": " + problem);
  }
  const std::vector<std::string>& issues() const { return issues_; }
  const std::string& file() const { return file_; }

 private:
  void add(std::string msg) {
    // Defaults are checked once per joint; report each problem once.
    if (std::find(issues_.begin(), issues_.end(), msg) == issues_.end()) {
      issues_.push_back(std::move(msg));
    }
  }
  std::string file_;
  std::vector<std::string> issues_;
};

// Checks that a map holds only known, unique keys.
void check_keys(Ctx& ctx, const YAML::Node& map, const std::string& path,
                std::span<const std::string_view> allowed) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const YAML::Node& key_node = kv.first;
    if (!key_node.IsScalar()) {
      ctx.key_error(key_node, path, "keys must be plain names");
      continue;
    }
    const std::string& key = key_node.Scalar();
    const std::string key_path = join_path(path, key);
    if (!seen.insert(key).second) {
      ctx.key_error(key_node, key_path, "duplicate key");
      continue;
    }
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string msg = "unknown key";
    std::string_view best;
    std::size_t best_d = 3;  // suggest only close matches
    for (auto a : allowed) {
      const std::size_t d = edit_distance(key, a);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    if (!best.empty()) msg += " (did you mean '" + std::string(best) + "'?)";
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    msg += "; expected one of: " + list;
    ctx.key_error(key_node, key_path, msg);
  }
}

void check_keys(Ctx& ctx, const YAML::Node& map, const std::string& path,
                std::initializer_list<std::string_view> allowed) {
  check_keys(ctx, map, path, std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

struct Layer {
  YAML::Node node;  // a map
  std::string path;
};

// The maps that contribute to one section, highest priority first, plus the paths where the
// section could be written (for "missing" messages).
struct Layers {
  std::vector<Layer> present;
  std::vector<std::string> paths;
};

struct Found {
  YAML::Node node;
  std::string path;
};

std::optional<Found> find(const Layers& ls, std::string_view key) {
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const YAML::Node v = map[std::string(key)];
    if (v.IsDefined()) return Found{v, join_path(l.path, key)};
  }
  return std::nullopt;
}

std::string missing_message(const Layers& ls, std::string_view key) {
  std::string where;
  for (auto it = ls.paths.rbegin(); it != ls.paths.rend(); ++it) {
    where += (where.empty() ? "" : " or ") + *it;
  }
  (void)key;
  return "missing; set it in " + where;
}

void report_missing(Ctx& ctx, const Layers& ls, std::string_view key) {
  ctx.error(join_path(ls.paths.front(), key), missing_message(ls, key));
}

Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::initializer_list<std::string_view> allowed) {
  Layers out;
  for (const auto& p : ls.paths) out.paths.push_back(join_path(p, key));
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const YAML::Node v = map[std::string(key)];
    if (!v.IsDefined()) continue;
    const std::string path = join_path(l.path, key);
    if (!v.IsMap()) {
      ctx.error(v, path, "must be a mapping");
      continue;
    }
    check_keys(ctx, v, path, allowed);
    out.present.push_back(Layer{v, path});
  }
  return out;
}

std::optional<double> as_double(Ctx& ctx, const Found& f, Range range) {
  double v = 0.0;
  try {
    if (!f.node.IsScalar()) throw YAML::BadConversion(f.node.Mark());
    v = f.node.as<double>();
  } catch (const YAML::Exception&) {
    ctx.error(f.node, f.path, "must be a number");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    ctx.error(f.node, f.path, "must be a finite number");
    return std::nullopt;
  }
  if (!range.contains(v)) {
    ctx.error(f.node, f.path, "must be " + range.describe());
    return std::nullopt;
  }
  return v;
}

std::optional<int> as_int(Ctx& ctx, const Found& f, int lo, int hi) {
  long long v = 0;
  try {
    if (!f.node.IsScalar()) throw YAML::BadConversion(f.node.Mark());
    v = f.node.as<long long>();
  } catch (const YAML::Exception&) {
    ctx.error(f.node, f.path, "must be an integer");
    return std::nullopt;
  }
  if (v < lo || v > hi) {
    ctx.error(f.node, f.path,
              "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return std::nullopt;
  }
  return static_cast<int>(v);
}

std::optional<bool> as_bool(Ctx& ctx, const Found& f) {
  try {
    if (!f.node.IsScalar()) throw YAML::BadConversion(f.node.Mark());
    return f.node.as<bool>();
  } catch (const YAML::Exception&) {
    ctx.error(f.node, f.path, "must be true or false");
    return std::nullopt;
  }
}

template <typename E>
struct Choice {
  std::string_view name;
  E value;
};

template <typename E, std::size_t N>
std::optional<E> as_choice(Ctx& ctx, const Found& f, const std::array<Choice<E>, N>& choices) {
  if (f.node.IsScalar()) {
    for (const auto& c : choices) {
      if (f.node.Scalar() == c.name) return c.value;
    }
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + std::string(c.name);
  ctx.error(f.node, f.path, "must be one of " + list);
  return std::nullopt;
}

// Reads an optional number into `out` (left at its default when absent).
bool read(Ctx& ctx, const Layers& ls, std::string_view key, Range range, double& out) {
  auto f = find(ls, key);
  if (!f) return true;
  auto v = as_double(ctx, *f, range);
  if (v) out = *v;
  return v.has_value();
}

// Reads a required number; reports it missing when no layer has it.
bool read_required(Ctx& ctx, const Layers& ls, std::string_view key, Range range, double& out) {
  if (!find(ls, key)) {
    report_missing(ctx, ls, key);
    return false;
  }
  return read(ctx, ls, key, range, out);
}

bool read_int(Ctx& ctx, const Layers& ls, std::string_view key, int lo, int hi, int& out) {
  auto f = find(ls, key);
  if (!f) return true;
  auto v = as_int(ctx, *f, lo, hi);
  if (v) out = *v;
  return v.has_value();
}

template <typename E, std::size_t N>
bool read_choice(Ctx& ctx, const Layers& ls, std::string_view key,
                 const std::array<Choice<E>, N>& choices, E& out) {
  auto f = find(ls, key);
  if (!f) return true;
  auto v = as_choice(ctx, *f, choices);
  if (v) out = *v;
  return v.has_value();
}

constexpr std::array<Choice<PlantModel>, 2> kPlantModels{{
    {"linear", PlantModel::kLinear},
    {"nonlinear", PlantModel::kNonlinear},
}};
constexpr std::array<Choice<PlantPreset>, 4> kPlantPresets{{
    {"paper", PlantPreset::kPaper},
    {"table1", PlantPreset::kTable1},
    {"physical", PlantPreset::kPhysical},
    {"custom", PlantPreset::kCustom},
}};
constexpr std::array<Choice<ControllerType>, 4> kControllerTypes{{
    {"fopd", ControllerType::kFoPd},
    {"pd", ControllerType::kPd},
    {"pid", ControllerType::kPid},
    {"fopid", ControllerType::kFoPid},
}};
constexpr std::array<Choice<fractional::Method>, 3> kFractionalMethods{{
    {"oustaloup", fractional::Method::kOustaloup},
    {"refined_oustaloup", fractional::Method::kRefinedOustaloup},
    {"gl", fractional::Method::kGrunwaldLetnikov},
}};
constexpr std::array<Choice<ShaperType>, 8> kShaperTypes{{
    {"zvd", ShaperType::kZvd},
    {"zv", ShaperType::kZv},
    {"zvdd", ShaperType::kZvdd},
    {"ei", ShaperType::kEi},
    {"ei2", ShaperType::kEi2},
    {"ei3", ShaperType::kEi3},
    {"mzv", ShaperType::kMzv},
    {"none", ShaperType::kNone},
}};

template <typename E, std::size_t N>
std::string_view name_of(const std::array<Choice<E>, N>& choices, E v) {
  for (const auto& c : choices) {
    if (c.value == v) return c.name;
  }
  return "?";
}

bool valid_identifier(const std::string& s, std::size_t max_len, bool allow_dash) {
  if (s.empty() || s.size() > max_len || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || (allow_dash && c == '-');
  });
}

// The Nyquist frequency pi / Ts bounds every frequency a sampled loop can realise.
Range below_nyquist(double sample_time_s) { return open(0.0, std::numbers::pi / sample_time_s); }

void parse_physical(Ctx& ctx, const Layers& ls, bool all_required, PhysicalParams& p) {
  auto rd = all_required ? read_required : read;
  rd(ctx, ls, "stroke_m", positive(), p.stroke_m);
  rd(ctx, ls, "bore_m", positive(), p.bore_m);
  const bool rod_ok = rd(ctx, ls, "rod_m", positive(), p.rod_m);
  rd(ctx, ls, "load_mass_kg", positive(), p.load_mass_kg);
  rd(ctx, ls, "bulk_modulus_pa", positive(), p.bulk_modulus_pa);
  rd(ctx, ls, "damping_ratio", open(0.0, 10.0), p.damping_ratio);
  rd(ctx, ls, "valve_area_gradient_m", positive(), p.valve_area_gradient_m);
  rd(ctx, ls, "valve_rated_pressure_drop_pa", positive(), p.valve_rated_pressure_drop_pa);
  rd(ctx, ls, "oil_density_kg_m3", positive(), p.oil_density_kg_m3);
  if (rod_ok && p.rod_m > 0.0 && p.bore_m > 0.0 && p.rod_m >= p.bore_m) {
    auto f = find(ls, "rod_m");
    ctx.error(f ? f->node : YAML::Node(), f ? f->path : ls.paths.front() + ".rod_m",
              "the rod must be thinner than the bore (bore_m)");
  }
}

PlantConfig parse_plant(Ctx& ctx, const Layers& joint) {
  PlantConfig p;
  const Layers ls =
      child(ctx, joint, "plant", {"model", "preset", "gain_scale", "linear", "physical"});
  read_choice(ctx, ls, "model", kPlantModels, p.model);
  read_choice(ctx, ls, "preset", kPlantPresets, p.preset);
  read(ctx, ls, "gain_scale", Range{0.0, 10.0, false, true}, p.gain_scale);
  const std::string preset_name(name_of(kPlantPresets, p.preset));

  const auto linear = find(ls, "linear");
  if (linear && p.preset != PlantPreset::kCustom) {
    ctx.error(linear->node, linear->path,
              "only with preset custom (preset is " + preset_name + ")");
  }
  const auto physical = find(ls, "physical");
  if (physical && p.preset != PlantPreset::kPhysical && p.preset != PlantPreset::kTable1) {
    ctx.error(physical->node, physical->path,
              "only with preset physical or table1 (preset is " + preset_name + ")");
  }

  switch (p.preset) {
    case PlantPreset::kPaper:
      break;
    case PlantPreset::kTable1:
    case PlantPreset::kPhysical: {
      const Layers phys =
          child(ctx, ls, "physical",
                {"stroke_m", "bore_m", "rod_m", "load_mass_kg", "bulk_modulus_pa", "damping_ratio",
                 "valve_area_gradient_m", "valve_rated_pressure_drop_pa", "oil_density_kg_m3"});
      const bool all_required = p.preset == PlantPreset::kPhysical;
      PhysicalParams pp = all_required ? PhysicalParams{} : table1_physical_params();
      if (all_required && phys.present.empty()) {
        report_missing(ctx, ls, "physical");
      } else {
        parse_physical(ctx, phys, all_required, pp);
      }
      p.physical = pp;
      break;
    }
    case PlantPreset::kCustom: {
      const Layers lin = child(ctx, ls, "linear", {"velocity_gain", "omega_h_rad_s", "zeta_h"});
      if (lin.present.empty()) {
        report_missing(ctx, ls, "linear");
        break;
      }
      plant::LinearPlant lp;
      read_required(ctx, lin, "velocity_gain", positive(), lp.velocity_gain);
      read_required(ctx, lin, "omega_h_rad_s", positive(), lp.omega_h);
      read_required(ctx, lin, "zeta_h", open(0.0, 10.0), lp.zeta_h);
      p.linear = lp;
      break;
    }
  }
  if (p.model == PlantModel::kNonlinear &&
      (p.preset == PlantPreset::kPaper || p.preset == PlantPreset::kCustom)) {
    const auto f = find(ls, "model");
    ctx.error(
        f->node, f->path,
        "the nonlinear model needs physical parameters: use preset table1 or physical (preset "
        "is " +
            preset_name + ")");
  }
  return p;
}

ControllerGains parse_gains(Ctx& ctx, const Layers& ls, ControllerType type) {
  ControllerGains g;
  g.type = type;
  const bool has_i = type == ControllerType::kPid || type == ControllerType::kFoPid;
  const bool fractional = type == ControllerType::kFoPd || type == ControllerType::kFoPid;
  const std::string type_name(name_of(kControllerTypes, type));
  read_required(ctx, ls, "kp", positive(), g.kp);
  read_required(ctx, ls, "kd", non_negative(), g.kd);
  auto not_a_parameter = [&](std::string_view key) {
    if (auto f = find(ls, key)) {
      ctx.error(f->node, f->path, "not a parameter of a " + type_name + " controller");
    }
  };
  if (has_i) {
    read_required(ctx, ls, "ki", non_negative(), g.ki);
  } else {
    not_a_parameter("ki");
  }
  if (fractional) {
    read_required(ctx, ls, "mu", open(0.0, 2.0), g.mu);
    not_a_parameter("derivative_filter_s");
  } else {
    not_a_parameter("mu");
    read(ctx, ls, "derivative_filter_s", non_negative(), g.derivative_filter_s);
  }
  if (type == ControllerType::kFoPid) {
    read_required(ctx, ls, "lambda", open(0.0, 2.0), g.lambda);
  } else {
    not_a_parameter("lambda");
  }
  return g;
}

ControllerConfig parse_controller(Ctx& ctx, const Layers& joint, double ts) {
  ControllerConfig c;
  const Layers ls =
      child(ctx, joint, "controller",
            {"type", "gains", "tuning", "approximation", "output_limits", "force_unstable"});
  if (!find(ls, "type")) {
    report_missing(ctx, ls, "type");
  } else {
    read_choice(ctx, ls, "type", kControllerTypes, c.type);
  }
  const std::string type_name(name_of(kControllerTypes, c.type));

  // gains and tuning exclude each other: the first layer that sets either decides.
  std::string_view law_key;
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const bool g = map["gains"].IsDefined();
    const bool t = map["tuning"].IsDefined();
    if (g && t) {
      ctx.error(join_path(l.path, "tuning"), "give either gains or tuning, not both");
    }
    if (g || t) {
      law_key = g ? "gains" : "tuning";
      break;
    }
  }
  if (law_key.empty()) {
    ctx.error(join_path(ls.paths.front(), "gains"),
              "missing; set gains or tuning in " + ls.paths.back() + " or " + ls.paths.front());
    c.law = ControllerGains{};
  } else if (law_key == "gains") {
    const Layers gl =
        child(ctx, ls, "gains", {"kp", "kd", "mu", "ki", "lambda", "derivative_filter_s"});
    c.law = parse_gains(ctx, gl, c.type);
  } else {
    const Layers tl = child(ctx, ls, "tuning", {"wcg_rad_s", "phase_margin_deg"});
    TuningSpec t;
    read_required(ctx, tl, "wcg_rad_s", below_nyquist(ts), t.wcg_rad_s);
    read_required(ctx, tl, "phase_margin_deg", open(0.0, 180.0), t.phase_margin_deg);
    if (c.type != ControllerType::kFoPd && c.type != ControllerType::kPd) {
      // (wcg, phase margin) fix two unknowns (pd) or three with the flat-phase condition (fopd);
      // pid and fopid have more gains than the spec has conditions.
      ctx.error(tl.present.front().path, "the tuner designs fopd and pd only; give gains for a " +
                                             type_name + " controller");
    }
    c.law = t;
  }

  const Layers al = child(ctx, ls, "approximation",
                          {"method", "order", "band_low_rad_s", "band_high_rad_s", "gl_memory"});
  auto& a = c.approximation;
  read_choice(ctx, al, "method", kFractionalMethods, a.method);
  // The fractional library's own bound: an order it cannot design is an issue here, with the
  // file and line, not a failure of the controller's set-up later.
  read_int(ctx, al, "order", 1, fractional::kMaxOustaloupOrder, a.order);
  const bool lo_ok = read(ctx, al, "band_low_rad_s", positive(), a.omega_low);
  const bool hi_ok = read(ctx, al, "band_high_rad_s", below_nyquist(ts), a.omega_high);
  int gl_memory = static_cast<int>(a.gl_memory);
  if (read_int(ctx, al, "gl_memory", 1, 1000000, gl_memory))
    a.gl_memory = static_cast<std::size_t>(gl_memory);
  if (lo_ok && hi_ok && a.omega_low >= a.omega_high) {
    auto f = find(al, "band_high_rad_s");
    ctx.error(f ? f->node : YAML::Node(),
              f ? f->path : join_path(al.paths.front(), "band_high_rad_s"),
              "must be above band_low_rad_s");
  }

  const Layers ol = child(ctx, ls, "output_limits", {"min", "max"});
  const bool min_ok = read(ctx, ol, "min", closed(-1.0, 0.0), c.output_min);
  const bool max_ok = read(ctx, ol, "max", closed(0.0, 1.0), c.output_max);
  if (min_ok && max_ok && c.output_min >= c.output_max) {
    ctx.error(join_path(ol.paths.front(), "max"), "must be above min");
  }
  if (auto f = find(ls, "force_unstable")) {
    if (auto v = as_bool(ctx, *f)) c.force_unstable = *v;
  }
  return c;
}

ShaperConfig parse_shaper(Ctx& ctx, const Layers& joint, double ts) {
  ShaperConfig s;
  const Layers ls = child(ctx, joint, "shaper", {"type", "design", "tolerance"});
  read_choice(ctx, ls, "type", kShaperTypes, s.type);
  read(ctx, ls, "tolerance", open(0.0, 1.0), s.tolerance);
  // design: the scalar "auto", or a map {omega_rad_s, zeta} merged over lower layers' maps.
  Layers mode_layers;
  for (const auto& p : ls.paths) mode_layers.paths.push_back(join_path(p, "design"));
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const YAML::Node d = map["design"];
    if (!d.IsDefined()) continue;
    const std::string path = join_path(l.path, "design");
    if (d.IsScalar() && d.Scalar() == "auto") break;
    if (!d.IsMap()) {
      ctx.error(d, path, "must be auto or a mapping {omega_rad_s, zeta}");
      break;
    }
    check_keys(ctx, d, path, {"omega_rad_s", "zeta"});
    mode_layers.present.push_back(Layer{d, path});
  }
  if (!mode_layers.present.empty()) {
    ShaperMode m;
    // Impulses half a damped period apart must be at least one sample apart.
    read_required(ctx, mode_layers, "omega_rad_s", below_nyquist(ts), m.omega_rad_s);
    read_required(ctx, mode_layers, "zeta", Range{0.0, 1.0, true, false}, m.zeta);
    s.mode = m;
  }
  return s;
}

JointLimits parse_limits(Ctx& ctx, const Layers& joint, const PlantConfig& plant) {
  JointLimits lim;
  const Layers ls = child(ctx, joint, "limits",
                          {"position_min_m", "position_max_m", "velocity_max_m_s",
                           "acceleration_max_m_s2", "jerk_max_m_s3", "stop_deceleration_m_s2"});
  // Positions are rod extensions from the retracted end stop, so never negative.
  const bool min_ok = read_required(ctx, ls, "position_min_m", non_negative(), lim.position_min_m);
  const bool max_ok = read_required(ctx, ls, "position_max_m", positive(), lim.position_max_m);
  read_required(ctx, ls, "velocity_max_m_s", positive(), lim.velocity_max_m_s);
  const bool acc_ok =
      read_required(ctx, ls, "acceleration_max_m_s2", positive(), lim.acceleration_max_m_s2);
  const bool stop_ok =
      read_required(ctx, ls, "stop_deceleration_m_s2", positive(), lim.stop_deceleration_m_s2);
  if (acc_ok && stop_ok && lim.stop_deceleration_m_s2 < lim.acceleration_max_m_s2) {
    // A stop that brakes softer than the planned motion would travel further than the plan
    // (past a target that lies next to a limit).
    const auto f = find(ls, "stop_deceleration_m_s2");
    std::ostringstream s;
    s << "must be at least acceleration_max_m_s2 (" << lim.acceleration_max_m_s2
      << "): a stop brakes at least as hard as a planned motion";
    ctx.error(f->node, f->path, s.str());
  }
  if (find(ls, "jerk_max_m_s3")) {
    double j = 0.0;
    if (read(ctx, ls, "jerk_max_m_s3", positive(), j)) lim.jerk_max_m_s3 = j;
  }
  if (min_ok && max_ok) {
    const auto fmax = find(ls, "position_max_m");
    if (lim.position_max_m <= lim.position_min_m) {
      ctx.error(fmax->node, fmax->path, "must be above position_min_m");
    } else if (auto stroke = plant.stroke_m(); stroke && lim.position_max_m > *stroke) {
      std::ostringstream s;
      s << "exceeds the cylinder stroke " << *stroke << " m of the plant preset";
      ctx.error(fmax->node, fmax->path, s.str());
    }
  }
  return lim;
}

Timeouts parse_timeouts(Ctx& ctx, const Layers& joint) {
  Timeouts t;
  const Layers ls = child(ctx, joint, "timeouts", {"command_timeout_ticks", "input_timeout_ticks"});
  read_int(ctx, ls, "command_timeout_ticks", 1, 100000, t.command_timeout_ticks);
  read_int(ctx, ls, "input_timeout_ticks", 1, 100000, t.input_timeout_ticks);
  return t;
}

constexpr std::array<std::string_view, 6> kDefaultsKeys = {"sample_time_s", "plant",  "controller",
                                                           "shaper",        "limits", "timeouts"};
constexpr std::array<std::string_view, 7> kJointKeys = {
    "name", "sample_time_s", "plant", "controller", "shaper", "limits", "timeouts"};

JointConfig parse_joint(Ctx& ctx, int id, const Layers& ls) {
  JointConfig j;
  j.id = id;
  j.name = "joint" + std::to_string(id);
  // Names are per joint: only the joint's own layer (the first, when present) may set one.
  std::optional<Found> f;
  if (!ls.present.empty() && ls.present.front().path != "defaults") {
    const YAML::Node& map = ls.present.front().node;
    if (const YAML::Node n = map["name"]; n.IsDefined()) {
      f = Found{n, ls.present.front().path + ".name"};
    }
  }
  if (f) {
    if (f->node.IsScalar() && valid_identifier(f->node.Scalar(), 32, false)) {
      j.name = f->node.Scalar();
    } else {
      ctx.error(f->node, f->path,
                "must be a name of 1..32 characters [a-z0-9_] starting with a letter");
    }
  }
  read(ctx, ls, "sample_time_s", Range{0.0, 0.1, false, true}, j.sample_time_s);
  j.plant = parse_plant(ctx, ls);
  j.controller = parse_controller(ctx, ls, j.sample_time_s);
  j.shaper = parse_shaper(ctx, ls, j.sample_time_s);
  j.limits = parse_limits(ctx, ls, j.plant);
  j.timeouts = parse_timeouts(ctx, ls);
  return j;
}

void parse_poses(Ctx& ctx, const YAML::Node& poses, Params& params,
                 const std::array<bool, kJointCount>& limits_ok) {
  if (!poses.IsMap()) {
    ctx.error(poses, "poses", "must be a mapping NAME: [six positions, m]");
    return;
  }
  for (const auto& kv : poses) {
    if (!kv.first.IsScalar()) continue;
    const std::string name = kv.first.Scalar();
    const std::string path = "poses." + name;
    if (!valid_identifier(name, 63, true)) {
      ctx.key_error(kv.first, path,
                    "pose names are 1..63 characters [a-z0-9_-] starting with a letter");
      continue;
    }
    const YAML::Node& seq = kv.second;
    if (!seq.IsSequence() || seq.size() != kJointCount) {
      ctx.error(seq, path, "must be a list of six positions (m), joints 1..6");
      continue;
    }
    Pose pose;
    pose.name = name;
    bool ok = true;
    for (int i = 0; i < kJointCount; ++i) {
      const JointConfig& j = params.joints[static_cast<std::size_t>(i)];
      const Found f{seq[static_cast<std::size_t>(i)], path + "." + std::to_string(i + 1)};
      const Range r = limits_ok[static_cast<std::size_t>(i)]
                          ? closed(j.limits.position_min_m, j.limits.position_max_m)
                          : Range{};
      auto v = as_double(ctx, f, r);
      if (v) {
        pose.position_m[static_cast<std::size_t>(i)] = *v;
      } else {
        ok = false;
      }
    }
    if (ok) params.poses.push_back(pose);
  }
}

// Duplicate keys only (for maps whose keys are free names or ids).
void check_duplicates(Ctx& ctx, const YAML::Node& map, const std::string& path) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second) {
      ctx.key_error(kv.first, join_path(path, kv.first.Scalar()), "duplicate key");
    }
  }
}

// The same problem in several joints (typically a setting missing from the defaults) becomes one
// line: "joints.{1,2,3,4,5,6}.limits.velocity_max_m_s: missing; ...".
std::vector<std::string> merge_per_joint_issues(const std::vector<std::string>& issues) {
  struct Group {
    std::string head, path, problem, joints;
    std::size_t at = 0;  // index in out
  };
  // "HEAD: joints.N.PATH: PROBLEM" with PATH free of spaces, or nullopt.
  auto split = [](const std::string& issue) -> std::optional<std::array<std::string, 4>> {
    const std::string marker = ": joints.";
    const std::size_t p = issue.find(marker);
    if (p == std::string::npos) return std::nullopt;
    const std::size_t d = p + marker.size();
    if (d + 1 >= issue.size() || issue[d] < '1' || issue[d] > '6' || issue[d + 1] != '.') {
      return std::nullopt;
    }
    const std::size_t path_end = issue.find(": ", d + 2);
    if (path_end == std::string::npos) return std::nullopt;
    std::string path = issue.substr(d + 2, path_end - d - 2);
    if (path.find(' ') != std::string::npos) return std::nullopt;
    return std::array<std::string, 4>{issue.substr(0, p), std::string(1, issue[d]), path,
                                      issue.substr(path_end + 2)};
  };
  std::vector<std::string> out;
  std::vector<Group> groups;
  for (const auto& issue : issues) {
    const auto parts = split(issue);
    if (!parts) {
      out.push_back(issue);
      continue;
    }
    const auto& [head_part, joint, path_part, raw_problem] = *parts;
    // Named references: clang 14 cannot capture structured bindings in a lambda.
    const auto& head = head_part;
    const auto& path = path_part;
    // Problems that name the joint's own layer paths differ only in that joint number.
    std::string problem = raw_problem;
    const std::string own = "joints." + joint + ".";
    for (std::size_t pos; (pos = problem.find(own)) != std::string::npos;) {
      problem.replace(pos, own.size(), "joints.N.");
    }
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.head == head && g.path == path && g.problem == problem;
    });
    if (it == groups.end()) {
      groups.push_back({head, path, problem, joint, out.size()});
      out.push_back(issue);
    } else {
      it->joints += "," + joint;
      out[it->at] = it->head + ": joints.{" + it->joints + "}." + it->path + ": " + it->problem;
    }
  }
  return out;
}

Params parse_root(Ctx& ctx, const YAML::Node& root) {
  Params params;
  params.source = ctx.file();
  if (!root.IsMap()) {
    ctx.error(root, "(top level)", "must be a mapping with defaults, joints and poses");
    throw ConfigError(ctx.issues());
  }
  check_keys(ctx, root, "", {"version", "defaults", "joints", "poses"});
  if (const YAML::Node v = root["version"]; v.IsDefined()) {
    as_int(ctx, Found{v, "version"}, 1, 1);
  }
  std::optional<Layer> defaults;
  if (const YAML::Node d = root["defaults"]; d.IsDefined()) {
    if (d.IsMap()) {
      check_keys(ctx, d, "defaults", kDefaultsKeys);
      defaults = Layer{d, "defaults"};
    } else {
      ctx.error(d, "defaults", "must be a mapping");
    }
  }
  std::array<std::optional<Layer>, kJointCount> overrides;
  if (const YAML::Node js = root["joints"]; js.IsDefined()) {
    if (!js.IsMap()) {
      ctx.error(js, "joints", "must be a mapping from joint id (1..6) to settings");
    } else {
      check_duplicates(ctx, js, "joints");
      for (const auto& kv : js) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        const std::string path = "joints." + key;
        const auto id = as_int(ctx, Found{kv.first, path}, 1, kJointCount);
        if (!id) continue;
        if (!kv.second.IsMap()) {
          ctx.error(kv.second, path, "must be a mapping");
          continue;
        }
        check_keys(ctx, kv.second, path, kJointKeys);
        overrides[static_cast<std::size_t>(*id - 1)] = Layer{kv.second, path};
      }
    }
  }

  std::array<bool, kJointCount> limits_ok{};
  for (int id = 1; id <= kJointCount; ++id) {
    Layers ls;
    const auto& ov = overrides[static_cast<std::size_t>(id - 1)];
    if (ov) ls.present.push_back(*ov);
    if (defaults) ls.present.push_back(*defaults);
    ls.paths = {"joints." + std::to_string(id), "defaults"};
    const std::size_t before = ctx.issues().size();
    params.joints[static_cast<std::size_t>(id - 1)] = parse_joint(ctx, id, ls);
    limits_ok[static_cast<std::size_t>(id - 1)] = ctx.issues().size() == before;
  }

  // One plant ticks every joint, so they share one sample time.
  const JointConfig& first = params.joints[0];
  for (const auto& j : params.joints) {
    if (j.sample_time_s != first.sample_time_s) {
      std::ostringstream path;
      std::ostringstream problem;
      path << "joints." << j.id << ".sample_time_s = " << j.sample_time_s;
      problem << "every joint must use the same sample time (joint 1 has " << first.sample_time_s
              << ")";
      ctx.error(path.str(), problem.str());
    }
  }
  for (std::size_t a = 0; a < params.joints.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (params.joints[a].name == params.joints[b].name) {
        ctx.error("joints." + std::to_string(a + 1) + ".name = " + params.joints[a].name,
                  "already the name of joint " + std::to_string(b + 1));
        break;
      }
    }
  }
  if (const YAML::Node p = root["poses"]; p.IsDefined()) {
    if (p.IsMap()) check_duplicates(ctx, p, "poses");
    parse_poses(ctx, p, params, limits_ok);
  }
  if (!ctx.issues().empty()) throw ConfigError(merge_per_joint_issues(ctx.issues()));
  return params;
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> issues)
    : std::runtime_error(join_lines(issues)), issues_(std::move(issues)) {}

PhysicalParams table1_physical_params() {
  PhysicalParams p;
  p.stroke_m = 1.100;
  p.bore_m = 0.080;
  p.rod_m = 0.045;
  p.load_mass_kg = 2000.0;
  p.bulk_modulus_pa = 7.0e8;
  p.damping_ratio = 0.4;
  p.valve_area_gradient_m = 0.018;
  p.valve_rated_pressure_drop_pa = 1.6e6;
  p.oil_density_kg_m3 = 860.0;
  return p;
}

std::optional<double> PlantConfig::stroke_m() const {
  if (physical) return physical->stroke_m;
  return std::nullopt;
}

const JointConfig& Params::joint(int id) const {
  if (id < 1 || id > kJointCount) {
    throw std::out_of_range("joint id " + std::to_string(id) + " is not in 1..6");
  }
  return joints[static_cast<std::size_t>(id - 1)];
}

std::optional<int> Params::find_joint(std::string_view id_or_name) const {
  if (id_or_name.size() == 1 && id_or_name[0] >= '1' && id_or_name[0] <= '6') {
    return id_or_name[0] - '0';
  }
  for (const auto& j : joints) {
    if (j.name == id_or_name) return j.id;
  }
  return std::nullopt;
}

const Pose* Params::find_pose(std::string_view name) const {
  for (const auto& p : poses) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

Params parse_params(std::string_view yaml_text, const std::string& source) {
  Ctx ctx(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError({source + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg});
  }
  try {
    return parse_root(ctx, root);
  } catch (const YAML::Exception& e) {
    // Not expected (every access is checked), but a parser must never leak a foreign exception.
    throw ConfigError({source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg});
  }
}

Params load_params(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path + ": cannot read the parameter file"});
  std::ostringstream text;
  text << in.rdbuf();
  // Messages name the file as the user gave it.
  return parse_params(text.str(), path);
}

std::string_view to_string(PlantModel v) { return name_of(kPlantModels, v); }
std::string_view to_string(PlantPreset v) { return name_of(kPlantPresets, v); }
std::string_view to_string(controller::ControllerType v) { return name_of(kControllerTypes, v); }
std::string_view to_string(fractional::Method v) { return name_of(kFractionalMethods, v); }
std::string_view to_string(ShaperType v) { return name_of(kShaperTypes, v); }

}  // namespace bolter::config
