#include "bolter/services/transport_profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace bolter::services {
namespace {

namespace bt = bolter::transport;

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

std::string scalar(const YAML::Node& node, const std::string& key, const std::string& origin) {
  const YAML::Node v = node[key];
  if (!v) throw ProfileError(fmt::format("{}: missing key '{}'", origin, key));
  if (!v.IsScalar())
    throw ProfileError(
        fmt::format("{}: '{}' must be a single word, not a list or mapping", origin, key));
  return v.as<std::string>();
}

// Each topic line of an announcement as policy -> value.
using Settings = std::map<std::string, std::string>;

std::optional<std::pair<std::string, Settings>> parse_line(const std::string& line) {
  std::istringstream in(line);
  std::string topic, token;
  if (!(in >> topic)) return std::nullopt;
  Settings s;
  while (in >> token) {
    const auto eq = token.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == token.size()) return std::nullopt;
    s[token.substr(0, eq)] = token.substr(eq + 1);
  }
  if (s.empty()) return std::nullopt;
  return std::make_pair(topic, s);
}

}  // namespace

TopicLayout parse_topic_layout(const std::string& name) {
  if (name == "per-joint") return TopicLayout::kPerJoint;
  if (name == "keyed") return TopicLayout::kKeyed;
  throw std::invalid_argument("unknown topic layout '" + name + "' (per-joint | keyed)");
}

const char* to_string(TopicLayout layout) {
  return layout == TopicLayout::kPerJoint ? "per-joint" : "keyed";
}

std::string joint_topic(const std::string& base, int joint) {
  return fmt::format("{}/{}", base, joint);
}

std::vector<bt::TopicInfo> per_joint_topics() {
  std::vector<bt::TopicInfo> t;
  for (const char* base : {"bolter/joint_state", "bolter/reference"}) {
    const auto& info = bt::topic_info(base);
    for (int j = 1; j <= 6; ++j)
      t.push_back({joint_topic(base, j), info.type_name, info.default_profile, info.per_arm});
  }
  return t;
}

std::string view_topic(const std::string& topic) { return topic + "/view"; }

namespace {
// The one status topic with a view; it carries each status (20 Hz, below the view rate).
constexpr std::string_view kStatusWithView = "bolter/controller_status";

// The catalogue topic a name is, or is an arm's copy of; nullptr when neither.
const bt::TopicInfo* catalogue_topic(const std::string& topic) {
  const bt::TopicInfo* t = bt::find_topic(topic);
  if (t == nullptr)
    if (const auto split = bt::split_arm_topic(topic)) t = bt::find_topic(split->second);
  return t;
}

// view_period_of() for a catalogue topic (nullptr: none).
std::uint64_t view_period(const bt::TopicInfo* t, std::uint64_t stream_period_ticks) {
  if (t == nullptr) return 0;
  if (t->default_profile == "control") return stream_period_ticks;
  return t->name == kStatusWithView && stream_period_ticks > 0 ? 1 : 0;
}
}  // namespace

// A period of 1 stands for "views on" here: which topics have one does not depend on the rate.
bool has_view(const std::string& topic) { return view_period(catalogue_topic(topic), 1) > 0; }

std::uint64_t view_period_of(const std::string& topic, std::uint64_t stream_period_ticks) {
  return view_period(catalogue_topic(topic), stream_period_ticks);
}

std::vector<bt::TopicInfo> view_topics() {
  std::vector<bt::TopicInfo> out;
  for (const auto& t : bt::topics())
    if (has_view(t.name)) out.push_back({view_topic(t.name), t.type_name, "control", t.per_arm});
  return out;
}

std::vector<bt::TopicInfo> service_topics() {
  auto out = per_joint_topics();
  for (auto& t : view_topics()) out.push_back(std::move(t));
  return out;
}

bt::QosProfile view_qos() {
  bt::QosProfile q = bt::qos_profile("control").with_deadline(std::nullopt);
  q.name = "view";
  return q;
}

std::optional<bt::QosProfile> hot_path_qos(const std::string& name) {
  if (name == "control") return std::nullopt;
  if (name == "reliable")
    return bt::qos_profile("control").with_reliability(bt::Reliability::kReliable);
  if (name == "no-deadline") return bt::qos_profile("control").with_deadline(std::nullopt);
  if (name == "reliable-no-deadline")
    return bt::qos_profile("control")
        .with_reliability(bt::Reliability::kReliable)
        .with_deadline(std::nullopt);
  throw std::invalid_argument("unknown hot-path QoS '" + name + "' (" +
                              join(hot_path_qos_names(), " | ") + ")");
}

const std::vector<std::string>& hot_path_qos_names() {
  static const std::vector<std::string> names = {"control", "no-deadline", "reliable",
                                                 "reliable-no-deadline"};
  return names;
}

TransportProfile parse_transport_profile(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ProfileError(fmt::format("{}: not valid YAML: {}", origin, e.what()));
  }
  if (!root.IsMap())
    throw ProfileError(fmt::format(
        "{}: a transport profile is a mapping with the keys name, layout, hot_qos, command_qos, "
        "view_rate_hz",
        origin));
  static const std::vector<std::string> keys = {"name", "layout", "hot_qos", "command_qos",
                                                "view_rate_hz"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      throw ProfileError(
          fmt::format("{}: unknown key '{}' (known: {})", origin, key, join(keys, ", ")));
  }
  TransportProfile p;
  p.name = scalar(root, "name", origin);
  if (!valid_name(p.name))
    throw ProfileError(
        fmt::format("{}: name '{}': 1 to 64 letters, digits, '_', '.' or '-'", origin, p.name));
  const auto layout = scalar(root, "layout", origin);
  try {
    p.layout = parse_topic_layout(layout);
  } catch (const std::invalid_argument& e) {
    throw ProfileError(fmt::format("{}: layout: {}", origin, e.what()));
  }
  for (auto [key, field] : {std::pair{"hot_qos", &p.hot_qos}, {"command_qos", &p.command_qos}}) {
    *field = scalar(root, key, origin);
    try {
      hot_path_qos(*field);
    } catch (const std::invalid_argument& e) {
      throw ProfileError(fmt::format("{}: {}: {}", origin, key, e.what()));
    }
  }
  const auto rate = scalar(root, "view_rate_hz", origin);
  char* end = nullptr;
  p.view_rate_hz = std::strtod(rate.c_str(), &end);
  if (rate.empty() || end != rate.c_str() + rate.size() || !std::isfinite(p.view_rate_hz) ||
      p.view_rate_hz < 0.0)
    throw ProfileError(fmt::format(
        "{}: view_rate_hz '{}': a rate in Hz, 0 or more (0: no view topics)", origin, rate));
  return p;
}

std::uint64_t view_period_ticks(const TransportProfile& p, double sample_time_s) {
  if (p.view_rate_hz == 0.0) return 0;
  if (!(sample_time_s > 0.0) || p.view_rate_hz * sample_time_s > 1.0)
    throw ProfileError(
        fmt::format("transport profile '{}': view_rate_hz {} is above the loop's rate ({} Hz)",
                    p.name, p.view_rate_hz, 1.0 / sample_time_s));
  return static_cast<std::uint64_t>(std::llround(1.0 / (p.view_rate_hz * sample_time_s)));
}

TransportProfile load_transport_profile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ProfileError(file.string() + ": cannot read the transport profile");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_transport_profile(ss.str(), file.string());
}

std::string to_yaml(const TransportProfile& p) {
  return fmt::format("name: {}\nlayout: {}\nhot_qos: {}\ncommand_qos: {}\nview_rate_hz: {}\n",
                     p.name, to_string(p.layout), p.hot_qos, p.command_qos, p.view_rate_hz);
}

std::vector<TopicSetting> topic_settings(const TransportProfile& p) {
  const auto hot = [&](const bt::TopicInfo& t) {
    return TopicSetting{
        t.name, hot_path_qos(p.hot_qos).value_or(bt::qos_profile(t.default_profile)), "hot_qos"};
  };
  std::vector<TopicSetting> out;
  for (const auto& t : bt::topics()) {
    const bool keyed_hot = t.name == "bolter/joint_state" || t.name == "bolter/reference";
    if (t.name == "bolter/valve_command")
      out.push_back({t.name,
                     hot_path_qos(p.command_qos).value_or(bt::qos_profile(t.default_profile)),
                     "command_qos"});
    else if (keyed_hot && p.layout == TopicLayout::kKeyed)
      out.push_back(hot(t));
    else
      out.push_back({t.name, bt::qos_profile(t.default_profile), "catalogue"});
  }
  if (p.layout == TopicLayout::kPerJoint)
    for (const auto& t : per_joint_topics()) out.push_back(hot(t));
  if (p.view_rate_hz > 0.0)
    for (const auto& t : view_topics())
      out.push_back({t.name, view_qos(), "view_rate_hz", p.view_rate_hz});
  std::sort(out.begin(), out.end(),
            [](const TopicSetting& a, const TopicSetting& b) { return a.topic < b.topic; });
  return out;
}

std::string settings_line(const TopicSetting& s) {
  const auto& q = s.qos;
  return fmt::format(
      "{} reliability={} durability={} history={} deadline={}{}", s.topic,
      q.reliability == bt::Reliability::kReliable ? "reliable" : "best_effort",
      q.durability == bt::Durability::kTransientLocal ? "transient_local" : "volatile",
      q.history == bt::History::kKeepAll ? "keep_all" : fmt::format("keep_last({})", q.depth),
      q.deadline ? fmt::format("{}ns", q.deadline->count()) : "none",
      s.rate_hz ? fmt::format(" rate_hz={}", *s.rate_hz) : "");
}

std::string digest_of(const std::vector<std::string>& lines) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (const auto& line : lines)
    for (const char c : line + '\n') {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ULL;
    }
  return fmt::format("{:016x}", h);
}

Announcement announcement_of(const TransportProfile& profile, std::string process, std::string host,
                             std::uint32_t pid) {
  Announcement a{std::move(process), std::move(host), pid, profile.name, {}, {}};
  for (const auto& s : topic_settings(profile)) a.settings.push_back(settings_line(s));
  a.digest = digest_of(a.settings);
  return a;
}

std::vector<Disagreement> compare(const Announcement& ours, const Announcement& theirs) {
  if (ours.digest == theirs.digest && ours.settings == theirs.settings) return {};
  std::vector<Disagreement> out;
  const auto index = [&out](const Announcement& a, const char* side) {
    std::map<std::string, Settings> m;
    for (const auto& line : a.settings) {
      if (auto parsed = parse_line(line))
        m[parsed->first] = std::move(parsed->second);
      else
        out.push_back(
            {line, "announcement", std::string(side) + " line is not 'TOPIC key=value...'", ""});
    }
    return m;
  };
  const auto mine = index(ours, "our");
  const auto other = index(theirs, "their");
  std::map<std::string, std::pair<const Settings*, const Settings*>> topics;
  for (const auto& [t, s] : mine) topics[t].first = &s;
  for (const auto& [t, s] : other) topics[t].second = &s;
  for (const auto& [topic, pair] : topics) {
    const auto [o, t] = pair;
    if (!o || !t) {
      out.push_back({topic, "layout", t ? "present" : "absent", o ? "present" : "absent"});
      continue;
    }
    std::map<std::string, std::pair<std::string, std::string>> keys;
    for (const auto& [k, v] : *o) keys[k].first = v;
    for (const auto& [k, v] : *t) keys[k].second = v;
    for (const auto& [k, v] : keys)
      if (v.first != v.second)
        out.push_back({topic, k, v.second.empty() ? "absent" : v.second,
                       v.first.empty() ? "absent" : v.first});
  }
  if (out.empty())  // same lines in another order, or a digest computed differently
    out.push_back({"(all)", "digest", theirs.digest, ours.digest});
  return out;
}

std::string describe(const Announcement& theirs, const Disagreement& d) {
  const std::string who = fmt::format("{} on host {} (pid {}, profile '{}')", theirs.process,
                                      theirs.host, theirs.pid, theirs.profile);
  if (d.setting == "layout")
    return fmt::format("{}: topic {} {} in its layout, {} in this process's", who, d.topic,
                       d.theirs, d.ours);
  if (d.setting == "announcement") return fmt::format("{}: {}: '{}'", who, d.theirs, d.topic);
  return fmt::format("{}: topic {} {} {}, this process {}", who, d.topic, d.setting, d.theirs,
                     d.ours);
}

}  // namespace bolter::services
