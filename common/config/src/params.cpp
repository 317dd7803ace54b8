// Parameter-file parsing: the file's structure (version, defaults, joints, poses, planner,
// gravity) and the checks across joints. The joints' sections are sections.cpp (from the schema's
// entries), the reading itself the generic layered reader (yaml_reader.hpp).
//
// Each joint is parsed from a stack of layers (joints.N over defaults): a key is taken from the
// first layer that has it, a sub-map from every layer that has it, so every value, and every
// error, keeps the path where it was written.
#include "bolter/config/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "schema_fields.hpp"
#include "sections.hpp"
#include "yaml_reader.hpp"

namespace bolter::config {

namespace {

using yaml::Ctx;
using yaml::Found;
using yaml::join_path;
using yaml::Layer;
using yaml::Layers;

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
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
    if (!yaml::valid_identifier(name, 63, true)) {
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
      const Range r =
          limits_ok[static_cast<std::size_t>(i)]
              ? Range{j.limits.position_min_m, j.limits.position_max_m, true, true, false}
              : Range{};
      auto v = yaml::as_double(ctx, f, r);
      if (v) {
        pose.position_m[static_cast<std::size_t>(i)] = *v;
      } else {
        ok = false;
      }
    }
    if (ok) params.poses.push_back(pose);
  }
}

// A top-level section read from the schema's fields (planner:, gravity:): defaults, then the
// file's keys if it has the section.
template <typename S>
void read_section(Ctx& ctx, const YAML::Node& root, const std::string& name,
                  std::span<const schema::Field<S>> fields, S& out, double ts) {
  schema::apply_defaults(fields, out);
  const YAML::Node n = root[name];
  if (!n.IsDefined()) return;
  if (!n.IsMap()) {
    ctx.error(n, name, "must be a mapping");
    return;
  }
  const auto keys = schema::keys_of(fields);
  yaml::check_keys(ctx, n, name, std::span<const std::string_view>(keys));
  const Layers ls{{Layer{n, name}}, {name}};
  schema::read_fields(ctx, ls, fields, out, ts);
}

Params parse_root(Ctx& ctx, const YAML::Node& root) {
  Params params;
  params.source = ctx.file();
  if (!root.IsMap()) {
    ctx.error(root, "(top level)", "must be a mapping with defaults, joints and poses");
    throw ConfigError(ctx.issues());
  }
  yaml::check_keys(ctx, root, "", {"version", "defaults", "joints", "poses", "planner", "gravity"});
  if (const YAML::Node v = root["version"]; v.IsDefined()) {
    yaml::as_int(ctx, Found{v, "version"}, Range{1, 1, true, true, false});
  }
  std::optional<Layer> defaults;
  if (const YAML::Node d = root["defaults"]; d.IsDefined()) {
    if (d.IsMap()) {
      const auto keys = sections::joint_keys(false);
      yaml::check_keys(ctx, d, "defaults", std::span<const std::string_view>(keys));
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
      yaml::check_duplicates(ctx, js, "joints");
      for (const auto& kv : js) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        const std::string path = "joints." + key;
        const auto id =
            yaml::as_int(ctx, Found{kv.first, path}, Range{1, kJointCount, true, true, false});
        if (!id) continue;
        if (!kv.second.IsMap()) {
          ctx.error(kv.second, path, "must be a mapping");
          continue;
        }
        const auto keys = sections::joint_keys(true);
        yaml::check_keys(ctx, kv.second, path, std::span<const std::string_view>(keys));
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
    params.joints[static_cast<std::size_t>(id - 1)] = sections::parse_joint(ctx, id, ls);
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
    if (p.IsMap()) yaml::check_duplicates(ctx, p, "poses");
    parse_poses(ctx, p, params, limits_ok);
  }
  read_section(ctx, root, "planner", schema::planner_fields(), params.planner,
               params.sample_time_s());
  read_section(ctx, root, "gravity", schema::gravity_fields(), params.gravity,
               params.sample_time_s());
  if (!ctx.issues().empty()) throw ConfigError(yaml::merge_per_joint_issues(ctx.issues()));
  return params;
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> issues)
    : std::runtime_error(join_lines(issues)), issues_(std::move(issues)) {}

PhysicalParams table1_physical_params() {
  PhysicalParams p;
  schema::apply_defaults(schema::physical_fields(), p);  // Table 1 (bolter/plant/table1.hpp)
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

}  // namespace bolter::config
