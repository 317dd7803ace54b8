#include "specs.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/config/schema.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bolter::analyze {
namespace {

using controller::ControllerType;

// Appends instead of `"'" + std::string(s) + "'"`: GCC 12 at -O3 reports a false -Wrestrict in
// that operator+ chain (GCC bug 105329).
std::string squote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.append(1, '\'').append(s).append(1, '\'');
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "type:k1=v1,k2=v2" -> type and an ordered key/value map; duplicate keys are an error.
struct RawSpec {
  std::string type;
  std::map<std::string, std::string, std::less<>> values;
};

RawSpec split_spec(std::string_view text, std::string_view kind) {
  RawSpec raw;
  const auto colon = text.find(':');
  raw.type = std::string(trim(text.substr(0, colon)));
  if (raw.type.empty()) {
    throw SpecError(
        std::string(kind) + " spec " + squote(text) + ": missing type before ':' (e.g. " +
        (kind == "controller" ? "'fopd:kp=32,kd=0.189,mu=0.308'" : "'zvd:w=10,zeta=0.1'") + ")");
  }
  if (colon == std::string_view::npos) return raw;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    if (item.empty()) {
      throw SpecError(std::string(kind) + " spec " + squote(text) + ": empty item between commas");
    }
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw SpecError(std::string(kind) + " spec " + squote(text) + ": item " + squote(item) +
                      " is not key=value");
    }
    const std::string key(trim(item.substr(0, eq)));
    const std::string value(trim(item.substr(eq + 1)));
    if (key.empty()) {
      throw SpecError(std::string(kind) + " spec " + squote(text) + ": item " + squote(item) +
                      " has no key");
    }
    if (!raw.values.emplace(key, value).second) {
      throw SpecError(std::string(kind) + " spec " + squote(text) + ": key " + squote(key) +
                      " given twice");
    }
  }
  return raw;
}

void reject_unknown_keys(const RawSpec& raw, const std::set<std::string, std::less<>>& allowed,
                         std::string_view text, std::string_view kind) {
  for (const auto& [key, value] : raw.values) {
    if (!allowed.contains(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw SpecError(std::string(kind) + " spec " + squote(text) + ": unknown key " + squote(key) +
                      " for type " + squote(raw.type) + " (allowed: " + list + ")");
    }
  }
}

class KeyReader {
 public:
  KeyReader(const RawSpec& raw, std::string_view text, std::string_view kind)
      : raw_(raw), text_(text), kind_(kind) {}

  std::optional<double> optional_number(std::string_view key) const {
    const auto it = raw_.values.find(key);
    if (it == raw_.values.end()) return std::nullopt;
    return parse_finite_double(it->second, where(key));
  }
  double required_number(std::string_view key) const {
    const auto v = optional_number(key);
    if (!v) {
      throw SpecError(std::string(kind_) + " spec " + squote(text_) + ": missing required key " +
                      squote(key) + " for type " + squote(raw_.type));
    }
    return *v;
  }
  std::optional<int> optional_integer(std::string_view key) const {
    const auto v = optional_number(key);
    if (!v) return std::nullopt;
    if (*v != std::floor(*v) || std::fabs(*v) > 1e9) {
      throw SpecError(where(key) + " must be an integer, got " +
                      squote(raw_.values.find(key)->second));
    }
    return static_cast<int>(*v);
  }
  std::optional<std::string> optional_word(std::string_view key) const {
    const auto it = raw_.values.find(key);
    if (it == raw_.values.end()) return std::nullopt;
    return it->second;
  }
  std::string where(std::string_view key) const {
    return std::string(kind_) + " spec " + squote(text_) + ": " + std::string(key);
  }

 private:
  const RawSpec& raw_;
  std::string_view text_;
  std::string_view kind_;
};

void require(bool ok, const std::string& message) {
  if (!ok) throw SpecError(message);
}

// The spec keys and the parameter-file entries (common/config's schema) they stand for: the
// names, ranges and defaults are the schema's.
struct SpecKey {
  std::string_view key;
  std::string_view path;
};
constexpr std::array<SpecKey, 16> kSpecKeys{{
    {"kp", "controller.gains.kp"},
    {"kd", "controller.gains.kd"},
    {"ki", "controller.gains.ki"},
    {"mu", "controller.gains.mu"},
    {"lambda", "controller.gains.lambda"},
    {"tf", "controller.gains.derivative_filter_s"},
    {"approx", "controller.approximation.method"},
    {"order", "controller.approximation.order"},
    {"wb", "controller.approximation.band_low_rad_s"},
    {"wh", "controller.approximation.band_high_rad_s"},
    {"memory", "controller.approximation.gl_memory"},
    {"umin", "controller.output_limits.min"},
    {"umax", "controller.output_limits.max"},
    {"w", "shaper.design.omega_rad_s"},
    {"zeta", "shaper.design.zeta"},
    {"v", "shaper.tolerance"},
}};

const config::ParamInfo& entry(std::string_view spec_key) {
  for (const auto& k : kSpecKeys) {
    if (k.key == spec_key) return config::param(k.path);
  }
  throw std::logic_error("no schema entry for spec key " + std::string(spec_key));
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double checked(const KeyReader& r, std::string_view key, double v) {
  return check_param(entry(key).path(), v, r.where(key));
}

double required_checked(const KeyReader& r, std::string_view key) {
  return checked(r, key, r.required_number(key));
}

std::optional<double> optional_checked(const KeyReader& r, std::string_view key) {
  const auto v = r.optional_number(key);
  if (v) checked(r, key, *v);
  return v;
}

std::optional<int> optional_integer_checked(const KeyReader& r, std::string_view key) {
  const auto v = r.optional_integer(key);
  if (v) checked(r, key, *v);
  return v;
}

unsigned law_bit(ControllerType type) {
  switch (type) {
    case ControllerType::kPd:
      return config::kPd;
    case ControllerType::kPid:
      return config::kPid;
    case ControllerType::kFoPd:
      return config::kFoPd;
    case ControllerType::kFoPid:
      return config::kFoPid;
  }
  return 0;
}

std::string choice_list(const config::ParamInfo& p, std::string_view skip = {}) {
  std::string list;
  for (const auto& c : p.choices) {
    if (c.name != skip) list += (list.empty() ? "" : ", ") + std::string(c.name);
  }
  return list;
}

}  // namespace

double check_param(std::string_view path, double v, std::string_view what) {
  const config::ParamInfo& p = config::param(path);
  config::Range range = p.range;
  if (range.hi_nyquist) {
    range.hi = std::numeric_limits<double>::infinity();
    range.hi_nyquist = false;
  }
  const bool integer = p.type == config::ParamType::kInteger;
  require(range.contains(v),
          std::string(what) + " must be " + range.describe(integer) + ", got " +
              (integer ? std::to_string(static_cast<long long>(v)) : format_number(v)) + " (" +
              p.path() + ")");
  return v;
}

double parse_finite_double(std::string_view value, std::string_view what) {
  const std::string_view v = trim(value);
  double out = 0.0;
  const char* first = v.data();
  const char* last = v.data() + v.size();
  if (!v.empty() && *first == '+') ++first;  // from_chars does not accept a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (v.empty() || ec != std::errc{} || ptr != last) {
    throw SpecError(std::string(what) + ": " + squote(value) + " is not a number");
  }
  if (!std::isfinite(out)) {
    throw SpecError(std::string(what) + ": " + squote(value) + " is not a finite number");
  }
  return out;
}

std::string_view to_string(controller::ControllerType type) { return config::to_string(type); }

ShaperType parse_shaper_type(std::string_view name) {
  const config::ParamInfo& p = config::param("shaper.type");
  for (const auto& c : p.choices) {
    if (c.name != name || name == "none") continue;
    switch (static_cast<config::ShaperType>(c.value)) {
      case config::ShaperType::kZv:
        return ShaperType::kZv;
      case config::ShaperType::kZvd:
        return ShaperType::kZvd;
      case config::ShaperType::kZvdd:
        return ShaperType::kZvdd;
      case config::ShaperType::kEi:
        return ShaperType::kEi;
      case config::ShaperType::kEi2:
        return ShaperType::kEi2Hump;
      case config::ShaperType::kEi3:
        return ShaperType::kEi3Hump;
      case config::ShaperType::kMzv:
        return ShaperType::kMzv;
      case config::ShaperType::kNone:
        break;
    }
  }
  throw SpecError("unknown shaper type " + squote(name) + " (expected " + choice_list(p, "none") +
                  " or auto:TYPE)");
}

ControllerSpec parse_controller_spec(std::string_view text) {
  constexpr std::string_view kKind = "controller";
  const RawSpec raw = split_spec(text, kKind);
  ControllerSpec spec;
  spec.text = std::string(text);
  auto& g = spec.gains;

  // The type names are the schema's controller.type; a law's gains are the schema entries
  // that law has.
  const config::ParamInfo& types = config::param("controller.type");
  const auto type = std::find_if(types.choices.begin(), types.choices.end(),
                                 [&](const config::ChoiceName& c) { return c.name == raw.type; });
  if (type == types.choices.end()) {
    throw SpecError("controller spec " + squote(text) + ": unknown controller type " +
                    squote(raw.type) + " (expected " + choice_list(types) + ")");
  }
  g.type = static_cast<ControllerType>(type->value);
  const bool fractional = g.type == ControllerType::kFoPd || g.type == ControllerType::kFoPid;
  std::set<std::string, std::less<>> allowed = {"umin", "umax"};
  for (const auto& k : kSpecKeys) {
    const config::ParamInfo& p = config::param(k.path);
    if (p.section == "controller.gains" && (p.laws & law_bit(g.type))) allowed.emplace(k.key);
    if (fractional && p.section == "controller.approximation") allowed.emplace(k.key);
  }
  reject_unknown_keys(raw, allowed, text, kKind);
  const KeyReader r(raw, text, kKind);

  // Gains the law has: required unless the schema gives a default; the others keep
  // ControllerGains' neutral values (mu = lambda = 1, ki = 0).
  for (std::string_view key : {"kp", "kd", "ki", "mu", "lambda", "tf"}) {
    if (!allowed.contains(key)) continue;
    const config::ParamInfo& p = entry(key);
    const double v = p.has_default() ? optional_checked(r, key).value_or(p.default_value)
                                     : required_checked(r, key);
    if (key == "kp") g.kp = v;
    if (key == "kd") g.kd = v;
    if (key == "ki") g.ki = v;
    if (key == "mu") g.mu = v;
    if (key == "lambda") g.lambda = v;
    if (key == "tf") g.derivative_filter_s = v;
  }

  auto& d = spec.discrete;
  if (const auto approx = r.optional_word("approx")) {
    // The schema's method names; "refined" is kept as the short form of refined_oustaloup.
    const config::ParamInfo& methods = entry("approx");
    const std::string name = *approx == "refined" ? "refined_oustaloup" : *approx;
    for (const auto& c : methods.choices) {
      if (c.name == name) d.approx = static_cast<fractional::Method>(c.value);
    }
    if (!d.approx) {
      throw SpecError(r.where("approx") + ": unknown approximation " + squote(*approx) +
                      " (expected " + choice_list(methods) + "; refined = refined_oustaloup)");
    }
  }
  d.order = optional_integer_checked(r, "order");
  d.omega_low = optional_checked(r, "wb");
  d.omega_high = optional_checked(r, "wh");
  if (d.omega_low && d.omega_high) {
    require(*d.omega_high > *d.omega_low, r.where("wh") + " must be > wb (" +
                                              std::to_string(*d.omega_high) +
                                              " <= " + std::to_string(*d.omega_low) + ")");
  }
  d.gl_memory = optional_integer_checked(r, "memory");
  d.u_min = optional_checked(r, "umin");
  d.u_max = optional_checked(r, "umax");
  if (d.u_min && d.u_max) {
    require(*d.u_min < *d.u_max, r.where("umin") + " must be < umax");
  }
  return spec;
}

ShaperSpec parse_shaper_spec(std::string_view text) {
  constexpr std::string_view kKind = "shaper";
  ShaperSpec spec;
  spec.text = std::string(text);
  std::string_view body = trim(text);
  if (body.starts_with("auto:")) {
    spec.automatic = true;
    body.remove_prefix(5);
    // "auto:zvd[,v=0.05]": the type is the first item, options follow after commas.
    const auto comma = body.find(',');
    const std::string type(trim(body.substr(0, comma)));
    if (type.empty()) {
      throw SpecError("shaper spec " + squote(text) +
                      ": missing type after 'auto:' (e.g. auto:zvd)");
    }
    spec.type = parse_shaper_type(type);
    std::string rebuilt = type;  // appended, not an operator+ chain (GCC bug 105329, above)
    if (comma != std::string_view::npos) rebuilt.append(1, ':').append(body.substr(comma + 1));
    const RawSpec raw = split_spec(rebuilt, kKind);
    reject_unknown_keys(raw, {"v"}, text, kKind);
    const KeyReader r(raw, text, kKind);
    spec.tolerance = optional_checked(r, "v").value_or(entry("v").default_value);
    return spec;
  }
  const RawSpec raw = split_spec(body, kKind);
  if (raw.type == "auto") {
    throw SpecError("shaper spec " + squote(text) + ": write auto:TYPE, e.g. auto:zvd");
  }
  spec.type = parse_shaper_type(raw.type);
  reject_unknown_keys(raw, {"w", "zeta", "v"}, text, kKind);
  const KeyReader r(raw, text, kKind);
  spec.omega = required_checked(r, "w");
  spec.zeta = required_checked(r, "zeta");
  spec.tolerance = optional_checked(r, "v").value_or(entry("v").default_value);
  return spec;
}

void validate_plant(const plant::LinearPlant& p, std::string_view where) {
  const std::string w(where);
  require(std::isfinite(p.velocity_gain) && p.velocity_gain > 0.0,
          w + ": velocity gain Kv must be finite and > 0, got " + std::to_string(p.velocity_gain));
  require(std::isfinite(p.omega_h) && p.omega_h > 0.0,
          w + ": omega_h must be finite and > 0, got " + std::to_string(p.omega_h));
  require(std::isfinite(p.zeta_h) && p.zeta_h > 0.0,
          w + ": zeta_h must be finite and > 0, got " + std::to_string(p.zeta_h));
}

PlantSpec parse_plant_spec(std::string_view text) {
  PlantSpec spec;
  spec.name = std::string(text);
  const std::string t(text);
  if (t.empty()) throw SpecError("plant spec is empty (expected paper, table1 or a YAML file)");
  const bool preset = t == "paper" || t == "table1";
  if (!preset) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(t, ec)) {
      throw SpecError("plant " + squote(t) + ": not a preset (paper, table1) and no such file");
    }
  }
  try {
    spec.plant = plant::plant_from_spec(t);
  } catch (const std::exception& e) {
    throw SpecError("plant " + squote(t) + ": " + e.what());
  }
  validate_plant(spec.plant, "plant " + squote(t));
  return spec;
}

}  // namespace bolter::analyze
