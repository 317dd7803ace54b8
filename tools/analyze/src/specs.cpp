#include "specs.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "bolter/fractional/oustaloup.hpp"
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

}  // namespace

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

std::string_view to_string(controller::ControllerType type) {
  switch (type) {
    case ControllerType::kPd:
      return "pd";
    case ControllerType::kPid:
      return "pid";
    case ControllerType::kFoPd:
      return "fopd";
    case ControllerType::kFoPid:
      return "fopid";
  }
  return "?";
}

ShaperType parse_shaper_type(std::string_view name) {
  static const std::map<std::string, ShaperType, std::less<>> kTypes = {
      {"zv", ShaperType::kZv},  {"zvd", ShaperType::kZvd},     {"zvdd", ShaperType::kZvdd},
      {"ei", ShaperType::kEi},  {"ei2", ShaperType::kEi2Hump}, {"ei3", ShaperType::kEi3Hump},
      {"mzv", ShaperType::kMzv}};
  const auto it = kTypes.find(name);
  if (it == kTypes.end()) {
    throw SpecError("unknown shaper type " + squote(name) +
                    " (expected zv, zvd, zvdd, ei, ei2, ei3, mzv or auto:TYPE)");
  }
  return it->second;
}

ControllerSpec parse_controller_spec(std::string_view text) {
  constexpr std::string_view kKind = "controller";
  const RawSpec raw = split_spec(text, kKind);
  ControllerSpec spec;
  spec.text = std::string(text);
  auto& g = spec.gains;

  std::set<std::string, std::less<>> allowed = {"kp", "kd", "umin", "umax"};
  if (raw.type == "pd") {
    g.type = ControllerType::kPd;
    allowed.insert("tf");
  } else if (raw.type == "pid") {
    g.type = ControllerType::kPid;
    allowed.insert({"ki", "tf"});
  } else if (raw.type == "fopd") {
    g.type = ControllerType::kFoPd;
    allowed.insert({"mu", "approx", "order", "wb", "wh", "memory"});
  } else if (raw.type == "fopid") {
    g.type = ControllerType::kFoPid;
    allowed.insert({"ki", "mu", "lambda", "approx", "order", "wb", "wh", "memory"});
  } else {
    throw SpecError("controller spec " + squote(text) + ": unknown controller type " +
                    squote(raw.type) + " (expected pd, pid, fopd or fopid)");
  }
  reject_unknown_keys(raw, allowed, text, kKind);
  const KeyReader r(raw, text, kKind);

  g.kp = r.required_number("kp");
  require(g.kp > 0.0, r.where("kp") + " must be > 0, got " + std::to_string(g.kp));
  g.kd = r.required_number("kd");
  require(g.kd >= 0.0, r.where("kd") + " must be >= 0, got " + std::to_string(g.kd));
  if (allowed.contains("ki")) {
    g.ki = r.required_number("ki");
    require(g.ki >= 0.0, r.where("ki") + " must be >= 0, got " + std::to_string(g.ki));
  }
  if (allowed.contains("mu")) {
    g.mu = r.required_number("mu");
    require(g.mu > 0.0 && g.mu < 2.0,
            r.where("mu") + " must be in (0, 2), got " + std::to_string(g.mu));
  } else {
    g.mu = 1.0;
  }
  if (allowed.contains("lambda")) {
    g.lambda = r.required_number("lambda");
    require(g.lambda > 0.0 && g.lambda < 2.0,
            r.where("lambda") + " must be in (0, 2), got " + std::to_string(g.lambda));
  } else {
    g.lambda = 1.0;
  }
  if (allowed.contains("tf")) {
    g.derivative_filter_s = r.optional_number("tf").value_or(0.0);
    require(g.derivative_filter_s >= 0.0,
            r.where("tf") + " must be >= 0, got " + std::to_string(g.derivative_filter_s));
  }

  auto& d = spec.discrete;
  if (const auto approx = r.optional_word("approx")) {
    if (*approx == "oustaloup") {
      d.approx = fractional::Method::kOustaloup;
    } else if (*approx == "refined") {
      d.approx = fractional::Method::kRefinedOustaloup;
    } else if (*approx == "gl") {
      d.approx = fractional::Method::kGrunwaldLetnikov;
    } else {
      throw SpecError(r.where("approx") + ": unknown approximation " + squote(*approx) +
                      " (expected oustaloup, refined or gl)");
    }
  }
  if (const auto order = r.optional_integer("order")) {
    require(*order >= 1 && *order <= fractional::kMaxOustaloupOrder,
            r.where("order") + " must be an integer in [1, " +
                std::to_string(fractional::kMaxOustaloupOrder) + "], got " +
                std::to_string(*order));
    d.order = *order;
  }
  d.omega_low = r.optional_number("wb");
  d.omega_high = r.optional_number("wh");
  if (d.omega_low) require(*d.omega_low > 0.0, r.where("wb") + " must be > 0");
  if (d.omega_high) require(*d.omega_high > 0.0, r.where("wh") + " must be > 0");
  if (d.omega_low && d.omega_high) {
    require(*d.omega_high > *d.omega_low, r.where("wh") + " must be > wb (" +
                                              std::to_string(*d.omega_high) +
                                              " <= " + std::to_string(*d.omega_low) + ")");
  }
  if (const auto memory = r.optional_integer("memory")) {
    require(*memory >= 1, r.where("memory") + " must be an integer >= 1");
    d.gl_memory = *memory;
  }
  d.u_min = r.optional_number("umin");
  d.u_max = r.optional_number("umax");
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
    spec.tolerance = r.optional_number("v").value_or(spec.tolerance);
    require(spec.tolerance > 0.0 && spec.tolerance < 0.3, r.where("v") + " must be in (0, 0.3)");
    return spec;
  }
  const RawSpec raw = split_spec(body, kKind);
  if (raw.type == "auto") {
    throw SpecError("shaper spec " + squote(text) + ": write auto:TYPE, e.g. auto:zvd");
  }
  spec.type = parse_shaper_type(raw.type);
  reject_unknown_keys(raw, {"w", "zeta", "v"}, text, kKind);
  const KeyReader r(raw, text, kKind);
  spec.omega = r.required_number("w");
  require(spec.omega > 0.0, r.where("w") + " must be > 0 rad/s, got " + std::to_string(spec.omega));
  spec.zeta = r.required_number("zeta");
  require(spec.zeta >= 0.0 && spec.zeta < 1.0,
          r.where("zeta") + " must be in [0, 1), got " + std::to_string(spec.zeta));
  spec.tolerance = r.optional_number("v").value_or(spec.tolerance);
  require(spec.tolerance > 0.0 && spec.tolerance < 0.3, r.where("v") + " must be in (0, 0.3)");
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
