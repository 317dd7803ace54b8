#include "bolter/bag/replay_policy.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "bolter/recorder/bag.hpp"
#include "bolter/transport/catalogue.hpp"

namespace bolter::bag {
namespace fs = std::filesystem;

namespace {

using Options = std::map<std::string, ArgKind>;

Options with(Options own, const std::vector<const Options*>& groups) {
  for (const auto* g : groups) own.insert(g->begin(), g->end());
  return own;
}

}  // namespace

const std::map<std::string, Options>& replay_services() {
  using K = ArgKind;
  // Every service: its parameter file, logging and the DDS vendor/domain (--dds-config names a
  // file anywhere and is left out: the replay uses the loopback configuration).
  static const Options common = {{"--params", K::kParams},
                                 {"--profile", K::kProfile},
                                 {"--log-level", K::kName},
                                 {"--dds-vendor", K::kName},
                                 {"--dds-domain", K::kNumber}};
  static const Options rt = {
      {"--cpu", K::kNumber}, {"--rt-priority", K::kNumber}, {"--mlockall", K::kFlag}};
  static const Options qos = {{"--hot-qos", K::kName}, {"--topics", K::kName}};
  static const std::map<std::string, Options> services = {
      {"bolter-plant-emulator", with({{"--mode", K::kName},
                                      {"--pace", K::kNumber},
                                      {"--ticks", K::kNumber},
                                      {"--duration", K::kNumber},
                                      {"--initial-pose", K::kName},
                                      {"--record", K::kRunPath},
                                      {"--record-max-ticks", K::kNumber},
                                      {"--breakpoints", K::kNumbers},
                                      {"--warmup-ticks", K::kNumber},
                                      {"--wait-start", K::kFlag},
                                      {"--resend-ms", K::kNumber},
                                      {"--lockstep-timeout-ms", K::kNumber},
                                      {"--arm-state-every", K::kNumber},
                                      {"--geometry", K::kGeometry},
                                      {"--expect-readers", K::kNumber},
                                      {"--no-observe-references", K::kFlag},
                                      {"--command-qos", K::kName}},
                                     {&common, &rt, &qos})},
      {"bolter-joint-controller", with({{"--joint", K::kNumbers},
                                        {"--joint-name", K::kName},
                                        {"--mode", K::kName},
                                        {"--force-unstable", K::kFlag},
                                        {"--status-every", K::kNumber},
                                        {"--reference", K::kName},
                                        {"--command-qos", K::kName}},
                                       {&common, &rt, &qos})},
      {"bolter-shaper",
       with({{"--joints", K::kNumbers}, {"--expect-readers", K::kNumber}}, {&common, &rt, &qos})},
      {"bolter-planner", with({{"--self-clock", K::kFlag},
                               {"--geometry", K::kGeometry},
                               {"--arms", K::kArms},
                               {"--clearance", K::kNumber},
                               {"--initial-pose", K::kName},
                               {"--heartbeat-period", K::kNumber},
                               {"--quiet", K::kFlag}},
                              {&common, &rt})},
  };
  return services;
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    static constexpr std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

std::size_t flow_nesting(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  for (const char ch : text) {
    if (ch == '[' || ch == '{') deepest = std::max(deepest, ++depth);
    if ((ch == ']' || ch == '}') && depth > 0) --depth;
  }
  return deepest;
}

std::string printable(std::string_view s, std::size_t max_bytes, bool keep_newlines) {
  std::string out;
  const auto shown = s.substr(0, max_bytes);
  std::size_t i = 0;
  while (i < shown.size()) {
    const auto c = static_cast<unsigned char>(shown[i]);
    if (c >= 0x80) {  // a whole well-formed UTF-8 character, else its bytes escaped
      std::size_t n = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
      if (n != 0 && i + n <= shown.size() && valid_utf8(shown.substr(i, n)) &&
          !(n == 2 && c == 0xC2 && static_cast<unsigned char>(shown[i + 1]) < 0xA0)) {  // C1
        out += shown.substr(i, n);
        i += n;
        continue;
      }
      out += fmt::format("\\x{:02x}", c);
    } else if (c == '\n' && keep_newlines) {
      out += '\n';
    } else if (c < 0x20 || c == 0x7F || c == '\\') {
      out += c == '\\' ? std::string("\\\\") : fmt::format("\\x{:02x}", c);
    } else {
      out += static_cast<char>(c);
    }
    ++i;
  }
  if (s.size() > max_bytes) out += fmt::format("... ({} bytes)", s.size());
  return out;
}

namespace {

// Every message: "<where>: <field>: <problem>".
struct Checker {
  const std::string& where;

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw recorder::BagError(fmt::format("{}: {}: {}", where, field, problem));
  }

  std::string scalar(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a single value");
    const auto& s = n.Scalar();
    if (s.size() > kMaxFieldBytes)
      fail(field, fmt::format("{} bytes (at most {} accepted)", s.size(), kMaxFieldBytes));
    if (!valid_utf8(s)) fail(field, fmt::format("'{}' is not UTF-8 text", printable(s, 64)));
    for (const char c : s)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        fail(field, fmt::format("'{}' holds a control character", printable(s, 64)));
    return s;
  }

  // [A-Za-z0-9_.-]+ not starting with '-' or '.', with the given placeholders allowed.
  bool is_name(const std::string& s, const std::set<std::string>& placeholders) const {
    std::string rest;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '{') {
        const auto close = s.find('}', i);
        if (close == std::string::npos || !placeholders.count(s.substr(i + 1, close - i - 1)))
          return false;
        rest += 'x';
        i = close;
        continue;
      }
      rest += s[i];
    }
    if (rest.empty() || rest[0] == '-' || rest[0] == '.') return false;
    return rest.find_first_not_of(
               "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
               "0123456789_.-") == std::string::npos;
  }

  static bool is_number(const std::string& s) {
    if (s.empty() || s.size() > 32 || !(std::isdigit(static_cast<unsigned char>(s[0])) != 0))
      return false;
    if (s.find_first_not_of("0123456789.eE+-") != std::string::npos) return false;
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      return used == s.size() && std::isfinite(v);
    } catch (const std::exception&) {
      return false;
    }
  }

  void value(ArgKind kind, const std::string& v, const std::string& field) const {
    static const std::set<std::string> numeric = {"joint", "ticks", "duration_s", "domain"};
    switch (kind) {
      case ArgKind::kFlag:
        return;
      case ArgKind::kNumber:
        if (is_number(v) || (v.size() > 2 && v.front() == '{' && v.back() == '}' &&
                             numeric.count(v.substr(1, v.size() - 2))))
          return;
        fail(field, "'" + v + "' is not a number");
      case ArgKind::kNumbers: {
        if (v == "{breakpoints}" || v == "{joint}") return;
        std::size_t pos = 0;
        for (;;) {
          const auto comma = v.find(',', pos);
          const auto part = v.substr(pos, comma == std::string::npos ? comma : comma - pos);
          if (!is_number(part) && part != "{joint}")
            fail(field, "'" + v + "' is not a comma-separated list of numbers");
          if (comma == std::string::npos) return;
          pos = comma + 1;
        }
      }
      case ArgKind::kName:
        if (v.size() <= 64 && is_name(v, {"mode", "vendor", "name", "joint", "arm"})) return;
        fail(field, "'" + v + "' is not a name (letters, digits, '_', '.', '-')");
      case ArgKind::kRunPath: {
        const std::string prefix = "{run_dir}/";
        if (v.rfind(prefix, 0) != 0)
          fail(field, "'" + v + "' is a path outside the replay's run directory (a replay " +
                          "writes only below {run_dir}/)");
        const fs::path rel = v.substr(prefix.size());
        if (rel.empty()) fail(field, "'" + v + "' names no file");
        for (const auto& part : rel)
          if (!is_name(part.string(), {"joint", "name", "arm"}))
            fail(field, "'" + v + "': '" + part.string() +
                            "' is not a plain file or directory name (a replay writes only " +
                            "below {run_dir}/)");
        return;
      }
      case ArgKind::kProfile:
        if (v == "{profile}") return;
        fail(field, "'" + v + "': the transport profile of a replay is its own ({profile})");
      case ArgKind::kParams:
        if (v == "{params}") return;
        fail(field, "'" + v + "': the parameter file of a replay is its own ({params})");
      case ArgKind::kGeometry:
        if (v == "{geometry}") return;
        fail(field, "'" + v + "': the geometry file of a replay is its own ({geometry})");
      case ArgKind::kArms: {
        if (v == "{arm}") return;
        std::size_t pos = 0;
        for (;;) {
          const auto comma = v.find(',', pos);
          const auto part = v.substr(pos, comma == std::string::npos ? comma : comma - pos);
          if (const auto error = transport::arm_name_error(part))
            fail(field, "'" + printable(v, 64) + "': " + *error);
          if (comma == std::string::npos) return;
          pos = comma + 1;
        }
      }
    }
  }

  // An argument list of `service`: options of its allow-list, each with a value of its kind.
  void args(const std::vector<std::string>& a, const std::string& service,
            const std::string& field) const {
    const auto& known = replay_services().at(service);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto f = fmt::format("{}[{}]", field, i);
      const auto it = known.find(a[i]);
      if (it == known.end()) {
        std::string list;
        for (const auto& [name, kind] : known) list += (list.empty() ? "" : " ") + name;
        fail(f, fmt::format("'{}' is not an option a replay passes to {} (known: {})", a[i],
                            service, list));
      }
      if (it->second == ArgKind::kFlag) continue;
      if (i + 1 >= a.size()) fail(f, "'" + a[i] + "' needs a value");
      ++i;
      value(it->second, a[i], fmt::format("{}[{}] (value of {})", field, i, a[i - 1]));
    }
  }
};

std::vector<std::string> list_of(const Checker& c, const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence()) c.fail(field, "expected a list");
  if (n.size() > 256) c.fail(field, fmt::format("{} entries (at most 256)", n.size()));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(c.scalar(n[i], fmt::format("{}[{}]", field, i)));
  return out;
}

void only_keys(const Checker& c, const YAML::Node& n, const std::string& field,
               const std::set<std::string>& allowed, const std::set<std::string>& refused) {
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) c.fail(field, "a key that is not a name");
    const auto key = c.scalar(kv.first, field + " key");
    if (refused.count(key))
      c.fail(field.empty() ? key : field + "." + key, "not taken from a recording (give the " +
                                                          std::string("deployment with ") +
                                                          "--deployment FILE)");
    if (!allowed.count(key)) c.fail(field.empty() ? key : field + "." + key, "unknown key");
  }
}

}  // namespace

ReplayDeployment trusted_replay_deployment(std::string_view yaml_text, const std::string& where,
                                           const fs::path& params,
                                           const std::vector<std::string>& recorder_args,
                                           const fs::path& profile, const fs::path& geometry) {
  const Checker c{where};
  if (yaml_text.size() > kMaxStoredFileBytes)
    c.fail("content",
           fmt::format("{} bytes (at most {} accepted)", yaml_text.size(), kMaxStoredFileBytes));
  if (!valid_utf8(yaml_text)) c.fail("content", "not UTF-8 text");
  if (const auto depth = flow_nesting(yaml_text); depth > kMaxYamlNesting)
    c.fail("content", fmt::format("nested {} levels deep (at most {})", depth, kMaxYamlNesting));
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    c.fail("content", std::string("not a deployment: ") + e.what());
  }
  if (!root.IsMap()) c.fail("content", "not a deployment (expected a mapping)");
  only_keys(c, root, "",
            {"name", "domain", "mode", "vendor", "params", "geometry", "transport_profile",
             "ready_timeout_s", "shutdown_timeout_s", "common_args", "arms", "processes"},
            {"hosts", "security"});

  YAML::Node out;
  out["name"] = "replay";
  if (root["name"]) {
    const auto name = c.scalar(root["name"], "name");
    if (name.size() > 64 || !c.is_name(name, {})) c.fail("name", "'" + name + "' is not a name");
    out["name"] = "replay-" + name;
  }
  if (root["domain"]) {
    const auto d = c.scalar(root["domain"], "domain");
    if (!Checker::is_number(d) || d.find_first_not_of("0123456789") != std::string::npos ||
        d.size() > 3 || std::stoi(d) > 232)
      c.fail("domain", "'" + d + "' is not a DDS domain (0..232)");
    out["domain"] = std::stoi(d);
  }
  if (root["mode"] && c.scalar(root["mode"], "mode") != "lockstep")
    c.fail("mode", "a replay runs in lockstep only");
  out["mode"] = "lockstep";
  auto vendor_of = [&](const YAML::Node& n, const std::string& field) {
    const auto v = c.scalar(n, field);
    if (v != "fast" && v != "cyclone") c.fail(field, "'" + v + "' is not fast or cyclone");
    return v;
  };
  const std::string vendor = root["vendor"] ? vendor_of(root["vendor"], "vendor") : "cyclone";
  out["vendor"] = vendor;
  std::set<std::string> vendors = {vendor};
  out["params"] = fs::absolute(params).string();  // the replay's own; the stored one is ignored
  if (root["transport_profile"]) {  // the stored path is ignored as the parameter file's is
    (void)c.scalar(root["transport_profile"], "transport_profile");
    if (profile.empty())
      c.fail("transport_profile",
             "the recording holds no transport profile file (record with bolter-recorder "
             "--profile FILE)");
    out["transport_profile"] = fs::absolute(profile).string();
  }
  if (root["geometry"]) {  // the stored path is ignored as the parameter file's is
    (void)c.scalar(root["geometry"], "geometry");
    if (geometry.empty())
      c.fail("geometry",
             "the recording holds no geometry file (record with bolter-recorder --geometry FILE)");
    out["geometry"] = fs::absolute(geometry).string();
  }
  for (const char* key : {"ready_timeout_s", "shutdown_timeout_s"})
    if (root[key]) {
      const auto v = c.scalar(root[key], key);
      if (!Checker::is_number(v) || std::stod(v) <= 0 || std::stod(v) > 600)
        c.fail(key, "'" + v + "' is not a number of seconds in (0, 600]");
      out[key] = std::stod(v);
    }
  std::vector<std::string> common = {"--params", "{params}"};
  if (root["transport_profile"]) common.insert(common.end(), {"--profile", "{profile}"});
  if (root["common_args"]) common = list_of(c, root["common_args"], "common_args");
  out["common_args"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& a : common) out["common_args"].push_back(a);

  // The booms: names only. Every arm replays with the recording's one parameter file, so an
  // arm's own file (which the recording does not hold) is refused rather than replaced.
  std::vector<std::string> arms;
  if (root["arms"]) {
    if (!root["arms"].IsSequence() || root["arms"].size() == 0 || root["arms"].size() > 16)
      c.fail("arms", "expected a list of 1 to 16 booms");
    for (std::size_t i = 0; i < root["arms"].size(); ++i) {
      const auto& a = root["arms"][i];
      const auto field = fmt::format("arms[{}]", i);
      if (!a.IsMap()) c.fail(field, "expected a mapping (name)");
      only_keys(c, a, field, {"name"}, {"params"});
      if (!a["name"]) c.fail(field + ".name", "missing");
      const auto name = c.scalar(a["name"], field + ".name");
      if (const auto error = transport::arm_name_error(name)) c.fail(field + ".name", *error);
      if (std::find(arms.begin(), arms.end(), name) != arms.end())
        c.fail(field + ".name", "a second arm called '" + name + "'");
      arms.push_back(name);
      YAML::Node q;
      q["name"] = name;
      out["arms"].push_back(q);
    }
  }

  const auto procs = root["processes"];
  if (!procs || !procs.IsSequence() || procs.size() == 0)
    c.fail("processes", "expected a non-empty list of processes");
  if (procs.size() > kMaxProcesses)
    c.fail("processes", fmt::format("{} entries (at most {})", procs.size(), kMaxProcesses));
  std::size_t started = 0;
  std::set<std::string> names = {"replay_recorder", "replay_changes"};
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const auto& p = procs[i];
    auto field = fmt::format("processes[{}]", i);
    if (!p.IsMap()) c.fail(field, "expected a mapping (name, service, args, ...)");
    only_keys(c, p, field,
              {"name", "service", "args", "vendor", "wait_ready", "restart", "joints", "arms"},
              {"host"});
    if (!p["service"]) c.fail(field + ".service", "missing");
    const auto service = c.scalar(p["service"], field + ".service");
    if (service == "bolter-recorder") continue;  // replaced by the replay's own recorder
    if (!replay_services().count(service)) {
      std::string list;
      for (const auto& [name, opts] : replay_services()) list += (list.empty() ? "" : ", ") + name;
      c.fail(field + ".service",
             fmt::format("'{}' is not a service a replay runs (a recording names services by "
                         "their bolter-* name only: {})",
                         service, list));
    }
    YAML::Node q;
    const auto name = p["name"] ? c.scalar(p["name"], field + ".name") : service;
    if (name.size() > 64 || !c.is_name(name, {"joint", "arm"}))
      c.fail(field + ".name", "'" + name + "' is not a process name (letters, digits, '_', '.', " +
                                  "'-', {joint}, {arm})");
    field = fmt::format("processes[{}] '{}'", i, name);
    q["name"] = name;
    q["service"] = service;
    c.args(common, service, "common_args (for " + service + ")");
    if (p["args"]) {
      const auto args = list_of(c, p["args"], field + ".args");
      c.args(args, service, field + ".args");
      q["args"] = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& a : args) q["args"].push_back(a);
    }
    if (p["vendor"]) {
      q["vendor"] = vendor_of(p["vendor"], field + ".vendor");
      vendors.insert(q["vendor"].Scalar());
    }
    if (p["wait_ready"]) {
      const auto w = c.scalar(p["wait_ready"], field + ".wait_ready");
      if (w != "true" && w != "false") c.fail(field + ".wait_ready", "'" + w + "': true | false");
      q["wait_ready"] = w == "true";
    }
    if (p["restart"]) {
      const auto r = c.scalar(p["restart"], field + ".restart");
      if (r != "never" && r != "on-failure" && r != "always")
        c.fail(field + ".restart", "'" + r + "': never | on-failure | always");
      q["restart"] = r;
    }
    // The launcher's own rules for names, checked here so that it refuses nothing later.
    std::vector<std::string> instances = {name};
    const auto substitute = [](std::string s, const std::string& key, const std::string& value) {
      for (auto pos = s.find(key); pos != std::string::npos; pos = s.find(key, pos + value.size()))
        s.replace(pos, key.size(), value);
      return s;
    };
    if (p["arms"]) {
      if (arms.empty()) c.fail(field + ".arms", "the deployment has no arms section");
      std::vector<std::string> chosen = arms;
      if (!p["arms"].IsScalar() || c.scalar(p["arms"], field + ".arms") != "all")
        chosen = list_of(c, p["arms"], field + ".arms");
      if (chosen.empty()) c.fail(field + ".arms", "an empty list");
      for (const auto& a : chosen)
        if (std::find(arms.begin(), arms.end(), a) == arms.end())
          c.fail(field + ".arms", "'" + a + "' is not one of the deployment's arms");
      if (name.find("{arm}") == std::string::npos)
        c.fail(field + ".name", "a per-arm entry needs {arm} in its name");
      q["arms"] = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& a : chosen) q["arms"].push_back(a);
      instances.clear();
      for (const auto& a : chosen) instances.push_back(substitute(name, "{arm}", a));
    }
    if (p["joints"]) {
      const auto joints = list_of(c, p["joints"], field + ".joints");
      if (joints.empty()) c.fail(field + ".joints", "an empty list");
      if (name.find("{joint}") == std::string::npos)
        c.fail(field + ".name", "a per-joint entry needs {joint} in its name");
      q["joints"] = YAML::Node(YAML::NodeType::Sequence);
      std::vector<std::string> per_joint;
      for (std::size_t j = 0; j < joints.size(); ++j) {
        if (joints[j].size() != 1 || joints[j][0] < '1' || joints[j][0] > '6')
          c.fail(fmt::format("{}.joints[{}]", field, j), "'" + joints[j] + "' is not a joint 1..6");
        q["joints"].push_back(joints[j][0] - '0');
        for (const auto& inst : instances)
          per_joint.push_back(substitute(inst, "{joint}", joints[j]));
      }
      instances = per_joint;
    }
    for (const auto& inst : instances)
      if (!names.insert(inst).second)
        c.fail(field + ".name", "a second process called '" + inst + "'");
    out["processes"].push_back(q);
    ++started;
  }
  if (started == 0) c.fail("processes", "no process a replay runs (only recorders)");
  YAML::Node rec;
  rec["name"] = "replay_recorder";
  rec["service"] = "bolter-recorder";
  rec["args"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& a : recorder_args) rec["args"].push_back(a);
  out["processes"].push_back(rec);
  YAML::Emitter e;
  e << out;
  return {std::string("# generated by bolter-bag check from ") + printable(where, 256) + "\n" +
              e.c_str() + "\n",
          vendors.size() > 1};
}

}  // namespace bolter::bag
