#include "bolter/launcher/deployment.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <bolter/transport/catalogue.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace bolter::launcher {
namespace fs = std::filesystem;

const char* to_string(Mode m) { return m == Mode::kLockstep ? "lockstep" : "realtime"; }

const char* to_string(RestartPolicy p) {
  switch (p) {
    case RestartPolicy::kNever:
      return "never";
    case RestartPolicy::kOnFailure:
      return "on-failure";
    case RestartPolicy::kAlways:
      return "always";
  }
  return "?";
}

namespace {

// Every message starts with "<file>: " so the user knows which file to fix.
[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw DeploymentError(fmt::format("{}: {}", file.string(), what));
}

void check_keys(const fs::path& file, const YAML::Node& node, const std::string& where,
                const std::set<std::string>& allowed) {
  for (const auto& kv : node) {
    // YAML allows a sequence or mapping as a key ("? - a"); it names nothing here
    // (tests/fuzz found it escaping as YAML::BadConversion).
    if (!kv.first.IsScalar()) fail(file, fmt::format("{}: a key that is not a name", where));
    const auto key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(file, fmt::format("{}: unknown key '{}' (allowed: {})", where, key, list));
    }
  }
}

std::string scalar(const fs::path& file, const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) fail(file, fmt::format("{}: expected a scalar value", where));
  return n.as<std::string>();
}

double number(const fs::path& file, const YAML::Node& n, const std::string& where) {
  const auto s = scalar(file, n, where);
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(file, fmt::format("{}: '{}' is not a finite number", where, s));
  }
}

int integer(const fs::path& file, const YAML::Node& n, const std::string& where) {
  const double v = number(file, n, where);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(file, fmt::format("{}: '{}' is not an integer", where, scalar(file, n, where)));
  return static_cast<int>(v);
}

bool boolean(const fs::path& file, const YAML::Node& n, const std::string& where) {
  const auto s = scalar(file, n, where);
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(file, fmt::format("{}: '{}' is not true or false", where, s));
}

std::string vendor_of(const fs::path& file, const YAML::Node& n, const std::string& where) {
  const auto v = scalar(file, n, where);
  if (v != "fast" && v != "cyclone")
    fail(file, fmt::format("{}: unknown vendor '{}' (fast | cyclone)", where, v));
  return v;
}

std::vector<std::string> string_list(const fs::path& file, const YAML::Node& n,
                                     const std::string& where) {
  if (!n.IsSequence()) fail(file, fmt::format("{}: expected a list", where));
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(scalar(file, n[i], fmt::format("{}[{}]", where, i)));
  return out;
}

// Replaces {joint} and {arm} early (they define the process identity); the rest stays.
std::string substitute(std::string s, const std::string& key, const std::string& value) {
  for (auto pos = s.find(key); pos != std::string::npos; pos = s.find(key, pos + value.size()))
    s.replace(pos, key.size(), value);
  return s;
}

std::vector<Arm> parse_arms(const fs::path& file, const YAML::Node& n, const fs::path& params) {
  if (!n.IsSequence() || n.size() == 0)
    fail(file, "arms: expected a non-empty list of booms (name, params)");
  std::vector<Arm> arms;
  for (size_t i = 0; i < n.size(); ++i) {
    const auto where = fmt::format("arms[{}]", i);
    if (!n[i].IsMap()) fail(file, fmt::format("{}: expected a mapping (name, params)", where));
    check_keys(file, n[i], where, {"name", "params"});
    if (!n[i]["name"]) fail(file, fmt::format("{}: missing 'name'", where));
    Arm a{scalar(file, n[i]["name"], where + ": name"), params};
    if (const auto error = bolter::transport::arm_name_error(a.name))
      fail(file, fmt::format("{}: {}", where, *error));
    for (const auto& other : arms)
      if (other.name == a.name) fail(file, fmt::format("{}: duplicate arm '{}'", where, a.name));
    if (n[i]["params"]) {
      const fs::path p = scalar(file, n[i]["params"], where + ": params");
      a.params = (p.is_relative() ? file.parent_path() / p : p).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(a.params, ec))
        fail(file, fmt::format("{}: params: file '{}' does not exist", where, a.params.string()));
    }
    arms.push_back(std::move(a));
  }
  return arms;
}

// A process entry's `arms`: "all" or a list of the deployment's arm names.
std::vector<const Arm*> process_arms(const fs::path& file, const YAML::Node& n,
                                     const std::vector<Arm>& arms, const std::string& where) {
  if (arms.empty())
    fail(file, fmt::format("{}: arms given but the deployment has no 'arms' section", where));
  std::vector<const Arm*> out;
  if (n.IsScalar() && n.as<std::string>() == "all") {
    for (const auto& a : arms) out.push_back(&a);
    return out;
  }
  for (const auto& name : string_list(file, n, where + ": arms (all, or a list of names)")) {
    const auto it =
        std::find_if(arms.begin(), arms.end(), [&](const Arm& a) { return a.name == name; });
    if (it == arms.end()) fail(file, fmt::format("{}: arms: unknown arm '{}'", where, name));
    out.push_back(&*it);
  }
  return out;
}

std::vector<Host> parse_hosts(const fs::path& file, const YAML::Node& n,
                              const std::string& default_vendor) {
  if (!n.IsSequence() || n.size() == 0)
    fail(file, "hosts: expected a non-empty list of hosts (name, address, interface, ...)");
  std::vector<Host> hosts;
  std::set<std::string> names, addresses;
  for (size_t i = 0; i < n.size(); ++i) {
    const auto& h = n[i];
    const auto where0 = fmt::format("hosts[{}]", i);
    if (!h.IsMap()) fail(file, fmt::format("{}: expected a mapping (name, address, ...)", where0));
    const auto where = h["name"] && h["name"].IsScalar()
                           ? fmt::format("host '{}'", h["name"].as<std::string>())
                           : where0;
    check_keys(file, h, where, {"name", "address", "interface", "vendor", "console"});
    for (const char* key : {"name", "address", "interface"})
      if (!h[key]) fail(file, fmt::format("{}: missing '{}'", where, key));
    Host host;
    host.name = scalar(file, h["name"], where + ": name");
    host.address = scalar(file, h["address"], where + ": address");
    host.interface = scalar(file, h["interface"], where + ": interface");
    host.vendor = h["vendor"] ? vendor_of(file, h["vendor"], where + ": vendor") : default_vendor;
    if (h["console"]) host.console = boolean(file, h["console"], where + ": console");
    // Host names become file and unit names.
    if (host.name.empty() ||
        host.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                    "0123456789_-") != std::string::npos)
      fail(file, fmt::format("{}: name '{}' may use only letters, digits, '_' and '-'", where,
                             host.name));
    in_addr a{};
    if (::inet_pton(AF_INET, host.address.c_str(), &a) != 1)
      fail(file, fmt::format("{}: address '{}' is not an IPv4 address", where, host.address));
    if (host.interface.empty() || host.interface.size() > 15 ||
        host.interface.find_first_of(" /") != std::string::npos)
      fail(file, fmt::format("{}: '{}' is not a network interface name", where, host.interface));
    if (!names.insert(host.name).second)
      fail(file, fmt::format("{}: duplicate host name '{}'", where, host.name));
    if (!addresses.insert(host.address).second)
      fail(file, fmt::format("{}: address {} is already another host's", where, host.address));
    hosts.push_back(std::move(host));
  }
  const auto consoles =
      std::count_if(hosts.begin(), hosts.end(), [](const Host& h) { return h.console; });
  if (consoles != 1)
    fail(file, fmt::format("hosts: exactly one host needs 'console: true' (its launcher drives "
                           "the scenario); {} have it",
                           consoles));
  return hosts;
}

}  // namespace

const Host& find_host(const Deployment& d, const std::string& name) {
  for (const auto& h : d.hosts)
    if (h.name == name) return h;
  std::string known;
  for (const auto& h : d.hosts) known += (known.empty() ? "" : ", ") + h.name;
  throw DeploymentError(
      fmt::format("unknown host '{}' (hosts: {})", name,
                  known.empty() ? "none, the deployment has no 'hosts' section" : known));
}

Deployment for_host(const Deployment& d, const std::string& name) {
  try {
    find_host(d, name);
  } catch (const DeploymentError& e) {
    throw DeploymentError(fmt::format("{}: {}", d.file.string(), e.what()));
  }
  Deployment out = d;
  out.processes.clear();
  for (const auto& p : d.processes)
    if (p.host == name) out.processes.push_back(p);
  return out;
}

std::string expand(const std::string& text, const std::map<std::string, std::string>& values) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    const auto open = text.find('{', i);
    if (open == std::string::npos) {
      out += text.substr(i);
      break;
    }
    const auto close = text.find('}', open);
    if (close == std::string::npos)
      throw DeploymentError("unterminated placeholder in '" + text + "'");
    out += text.substr(i, open - i);
    const auto key = text.substr(open + 1, close - open - 1);
    const auto it = values.find(key);
    if (it == values.end())
      throw DeploymentError(fmt::format("unknown placeholder '{{{}}}' in '{}'", key, text));
    out += it->second;
    i = close + 1;
  }
  return out;
}

Deployment parse_deployment(const std::string& yaml_text, const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(file, fmt::format("malformed YAML at line {}, column {}: {}", e.mark.line + 1,
                           e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) fail(file, "expected a mapping at the top level (name, processes, ...)");
  check_keys(file, root, "top level",
             {"name", "domain", "mode", "vendor", "params", "geometry", "transport_profile",
              "ready_timeout_s", "shutdown_timeout_s", "common_args", "hosts", "security", "arms",
              "processes"});

  Deployment d;
  d.file = fs::absolute(file);
  const auto base = d.file.parent_path();
  d.name = root["name"] ? scalar(file, root["name"], "name") : d.file.stem().string();
  if (root["domain"]) {
    d.domain = integer(file, root["domain"], "domain");
    if (d.domain < 0 || d.domain > 232)
      fail(file, fmt::format("domain: {} is out of range 0..232", d.domain));
  }
  if (root["mode"]) {
    const auto m = scalar(file, root["mode"], "mode");
    if (m == "lockstep")
      d.mode = Mode::kLockstep;
    else if (m == "realtime")
      d.mode = Mode::kRealtime;
    else
      fail(file, fmt::format("mode: unknown mode '{}' (lockstep | realtime)", m));
  }
  if (root["vendor"]) d.vendor = vendor_of(file, root["vendor"], "vendor");
  if (root["params"]) {
    fs::path p = scalar(file, root["params"], "params");
    if (p.is_relative()) p = base / p;
    d.params = p.lexically_normal();
    // The error_code form: a name the system refuses (a component over NAME_MAX bytes, say)
    // is a bad file, not an exception of std::filesystem's.
    std::error_code ec;
    if (!fs::exists(d.params, ec))
      fail(file, fmt::format("params: file '{}' does not exist{}", d.params.string(),
                             ec ? " (" + ec.message() + ")" : std::string()));
  }
  if (root["geometry"]) {
    const fs::path p = scalar(file, root["geometry"], "geometry");
    d.geometry = (p.is_relative() ? base / p : p).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(d.geometry, ec))
      fail(file, fmt::format("geometry: file '{}' does not exist", d.geometry.string()));
  }
  if (root["transport_profile"]) {
    fs::path p = scalar(file, root["transport_profile"], "transport_profile");
    if (p.is_relative()) p = base / p;
    d.transport_profile = p.lexically_normal();
    // Validated now, strictly: a bad profile stops the launch before any process starts.
    try {
      d.profile = bolter::services::load_transport_profile(d.transport_profile);
    } catch (const bolter::services::ProfileError& e) {
      fail(file, fmt::format("transport_profile: {}", e.what()));
    }
  }
  if (root["ready_timeout_s"]) {
    d.ready_timeout_s = number(file, root["ready_timeout_s"], "ready_timeout_s");
    if (d.ready_timeout_s <= 0) fail(file, "ready_timeout_s: must be > 0");
  }
  if (root["shutdown_timeout_s"]) {
    d.shutdown_timeout_s = number(file, root["shutdown_timeout_s"], "shutdown_timeout_s");
    if (d.shutdown_timeout_s <= 0) fail(file, "shutdown_timeout_s: must be > 0");
  }
  // Vendor and domain reach every process through BOLTER_DDS_VENDOR / BOLTER_DDS_DOMAIN (the
  // transport's defaults), so only the parameter file is passed on the command line.
  std::vector<std::string> common;
  if (!d.params.empty()) {
    common.push_back("--params");
    common.push_back("{params}");
  }
  if (!d.transport_profile.empty()) {
    common.push_back("--profile");
    common.push_back("{profile}");
  }
  if (root["common_args"]) common = string_list(file, root["common_args"], "common_args");

  if (root["hosts"]) d.hosts = parse_hosts(file, root["hosts"], d.vendor);
  if (root["arms"]) {
    // One boom per onboard computer set: the generated per-host files carry one parameter file.
    if (!d.hosts.empty()) fail(file, "arms: a deployment with a 'hosts' section runs one boom");
    d.arms = parse_arms(d.file, root["arms"], d.params);
  }
  if (const auto sec = root["security"]) {
    if (!sec.IsMap()) fail(file, "security: expected a mapping (pki, protection)");
    check_keys(file, sec, "security", {"pki", "protection"});
    Deployment::Security s;
    if (sec["pki"]) {
      fs::path p = scalar(file, sec["pki"], "security: pki");
      s.pki = (p.is_relative() ? base / p : p).lexically_normal();
    }
    if (sec["protection"]) s.protection = scalar(file, sec["protection"], "security: protection");
    if (s.protection != "encrypt" && s.protection != "sign")
      fail(file, fmt::format("security: protection: unknown '{}' (encrypt | sign)", s.protection));
    d.security = s;
  }

  const auto procs = root["processes"];
  if (!procs) fail(file, "missing 'processes' (the list of services to start)");
  if (!procs.IsSequence() || procs.size() == 0)
    fail(file, "processes: expected a non-empty list of process entries");

  std::set<std::string> names;
  for (size_t i = 0; i < procs.size(); ++i) {
    const auto& p = procs[i];
    const auto where0 = fmt::format("processes[{}]", i);
    if (!p.IsMap())
      fail(file, fmt::format("{}: expected a mapping (name, service, args, ...)", where0));
    const auto label = p["name"] && p["name"].IsScalar() ? p["name"].as<std::string>() : where0;
    const auto where = fmt::format("process '{}'", label);
    check_keys(
        file, p, where,
        {"name", "service", "args", "vendor", "wait_ready", "restart", "joints", "arms", "host"});
    if (!p["service"]) fail(file, fmt::format("{}: missing 'service' (the binary to run)", where));

    ProcessSpec spec;
    spec.name = p["name"] ? scalar(file, p["name"], where + ": name") : "";
    spec.service = scalar(file, p["service"], where + ": service");
    if (spec.service.empty()) fail(file, fmt::format("{}: empty 'service'", where));
    if (spec.name.empty()) spec.name = spec.service;
    spec.vendor = d.vendor;
    if (p["host"]) {
      spec.host = scalar(file, p["host"], where + ": host");
      if (d.hosts.empty())
        fail(file, fmt::format("{}: host '{}' given but the deployment has no 'hosts' section",
                               where, spec.host));
      try {
        spec.vendor = find_host(d, spec.host).vendor;
      } catch (const DeploymentError& e) {
        fail(file, fmt::format("{}: {}", where, e.what()));
      }
    } else if (!d.hosts.empty()) {
      fail(file, fmt::format("{}: missing 'host' (the deployment has a 'hosts' section, so every "
                             "process names the computer it runs on)",
                             where));
    }
    if (p["vendor"]) spec.vendor = vendor_of(file, p["vendor"], where + ": vendor");
    if (p["wait_ready"]) spec.wait_ready = boolean(file, p["wait_ready"], where + ": wait_ready");
    if (p["restart"]) {
      const auto r = scalar(file, p["restart"], where + ": restart");
      if (r == "never")
        spec.restart = RestartPolicy::kNever;
      else if (r == "on-failure")
        spec.restart = RestartPolicy::kOnFailure;
      else if (r == "always")
        spec.restart = RestartPolicy::kAlways;
      else
        fail(file, fmt::format("{}: restart: unknown policy '{}' (never | on-failure | always)",
                               where, r));
    }
    std::vector<std::string> args = common;
    if (p["args"]) {
      const auto own = string_list(file, p["args"], where + ": args");
      args.insert(args.end(), own.begin(), own.end());
    }

    std::vector<std::optional<int>> joints;
    if (p["joints"]) {
      if (!p["joints"].IsSequence() || p["joints"].size() == 0)
        fail(file, fmt::format("{}: joints: expected a non-empty list of joint ids 1..6", where));
      for (size_t j = 0; j < p["joints"].size(); ++j) {
        const int id = integer(file, p["joints"][j], fmt::format("{}: joints[{}]", where, j));
        if (id < 1 || id > 6)
          fail(file, fmt::format("{}: joints[{}]: joint id {} is out of range 1..6", where, j, id));
        joints.emplace_back(id);
      }
      if (spec.name.find("{joint}") == std::string::npos)
        fail(file, fmt::format("{}: a per-joint entry needs '{{joint}}' in its name", where));
    } else {
      joints.emplace_back(std::nullopt);
    }

    std::vector<const Arm*> arms = {nullptr};
    if (p["arms"]) {
      arms = process_arms(file, p["arms"], d.arms, where);
      if (spec.name.find("{arm}") == std::string::npos)
        fail(file, fmt::format("{}: a per-arm entry needs '{{arm}}' in its name", where));
    }
    spec.params = d.params;
    for (const Arm* arm : arms) {
      ProcessSpec per_arm = spec;
      std::vector<std::string> arm_args = args;
      if (arm) {
        per_arm.arm = arm->name;
        per_arm.params = arm->params;
        per_arm.name = substitute(spec.name, "{arm}", arm->name);
        for (auto& a : arm_args) a = substitute(a, "{arm}", arm->name);
        arm_args.insert(arm_args.end(), {"--arm", arm->name});
      }
      per_arm.name_pattern = per_arm.name;
      per_arm.arg_patterns = arm_args;
      for (const auto& j : joints) {
        ProcessSpec inst = per_arm;
        inst.joint = j;
        inst.args = arm_args;
        if (j) {
          inst.name = substitute(per_arm.name, "{joint}", std::to_string(*j));
          for (auto& a : inst.args) a = substitute(a, "{joint}", std::to_string(*j));
        }
        if (!names.insert(inst.name).second)
          fail(file, fmt::format("{}: duplicate process name '{}'", where, inst.name));
        d.processes.push_back(std::move(inst));
      }
    }
  }
  return d;
}

Deployment parse_deployment_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw DeploymentError(fmt::format("{}: cannot open the deployment file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_deployment(ss.str(), file);
}

namespace {
bool is_executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}
}  // namespace

std::optional<fs::path> find_binary(const std::string& name,
                                    const std::vector<fs::path>& search_dirs) {
  std::vector<fs::path> candidates;
  for (const auto& dir : search_dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    candidates.push_back(dir / name);
    // build/<area>/<component>/<binary>: look two levels down, in sorted order.
    std::vector<fs::path> subs;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory()) subs.push_back(e.path());
    std::sort(subs.begin(), subs.end());
    for (const auto& s : subs) {
      candidates.push_back(s / name);
      std::vector<fs::path> subs2;
      for (const auto& e : fs::directory_iterator(s, ec))
        if (e.is_directory()) subs2.push_back(e.path());
      std::sort(subs2.begin(), subs2.end());
      for (const auto& s2 : subs2) candidates.push_back(s2 / name);
    }
  }
  const auto it = std::find_if(candidates.begin(), candidates.end(), is_executable);
  if (it == candidates.end()) return std::nullopt;
  return fs::absolute(*it).lexically_normal();
}

void resolve_binaries(Deployment& d, const std::vector<fs::path>& search_dirs) {
  for (auto& p : d.processes) {
    if (p.service.find('/') != std::string::npos) {
      fs::path b = p.service;
      if (b.is_relative()) b = d.file.parent_path() / b;
      if (!is_executable(b))
        throw DeploymentError(
            fmt::format("{}: process '{}': service binary '{}' not found or not executable",
                        d.file.string(), p.name, b.string()));
      p.binary = fs::absolute(b).lexically_normal();
      continue;
    }
    const auto found = find_binary(p.service, search_dirs);
    if (!found) {
      std::string where;
      for (const auto& s : search_dirs) where += (where.empty() ? "" : ", ") + s.string();
      throw DeploymentError(fmt::format(
          "{}: process '{}': service binary '{}' not found (searched {} and two levels below; "
          "is it built?)",
          d.file.string(), p.name, p.service, where.empty() ? "nothing" : where));
    }
    p.binary = *found;
  }
}

}  // namespace bolter::launcher
