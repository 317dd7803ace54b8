#pragma once
// A generic reader for layered YAML files: values looked up through a stack of maps (highest
// priority first), typed and range-checked, every problem collected with the file, line, key
// path and value ("joints.yaml:27: joints.3.controller.gains.mu = 2.5: must be in (0, 2)").
// Knows nothing about joints; the schema (schema_fields.hpp) and params.cpp build on it.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bolter/config/schema.hpp"

namespace bolter::config::yaml {

std::string join_path(const std::string& prefix, std::string_view key);

class Ctx {
 public:
  explicit Ctx(std::string file) : file_(std::move(file)) {}
  // A problem with a value that is in the file: "file:line: path = value: problem".
  void error(const YAML::Node& node, const std::string& path, const std::string& problem);
  // A problem with a key itself (unknown, duplicate): "file:line: path: problem".
  void key_error(const YAML::Node& key, const std::string& path, const std::string& problem);
  // A problem with no single value to point at (missing keys, cross-checks).
  void error(const std::string& path, const std::string& problem);
  const std::vector<std::string>& issues() const { return issues_; }
  const std::string& file() const { return file_; }

 private:
  void add(std::string msg);
  std::string file_;
  std::vector<std::string> issues_;
};

// Checks that a map holds only known, unique keys (unknown ones get a "did you mean").
void check_keys(Ctx& ctx, const YAML::Node& map, const std::string& path,
                std::span<const std::string_view> allowed);
void check_keys(Ctx& ctx, const YAML::Node& map, const std::string& path,
                std::initializer_list<std::string_view> allowed);
// Duplicate keys only (for maps whose keys are free names or ids).
void check_duplicates(Ctx& ctx, const YAML::Node& map, const std::string& path);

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

// The first layer's value of `key`.
std::optional<Found> find(const Layers& ls, std::string_view key);
void report_missing(Ctx& ctx, const Layers& ls, std::string_view key);
// The sub-map `key` of every layer that has it, its keys checked against `allowed`.
Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::span<const std::string_view> allowed);
Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::initializer_list<std::string_view> allowed);

std::optional<double> as_double(Ctx& ctx, const Found& f, const Range& range);
std::optional<long long> as_int(Ctx& ctx, const Found& f, const Range& range);
std::optional<bool> as_bool(Ctx& ctx, const Found& f);
std::optional<int> as_choice(Ctx& ctx, const Found& f, std::span<const ChoiceName> choices);
// A value of the schema entry `info` (number, integer, bool 0/1, or a choice's enum value),
// checked against its range at sample time ts; kText entries are not values (nullopt).
std::optional<double> as_value(Ctx& ctx, const Found& f, const ParamInfo& info, double ts);

bool valid_identifier(const std::string& s, std::size_t max_len, bool allow_dash);

// The same problem in several joints (typically a setting missing from the defaults) becomes one
// line: "joints.{1,2,3,4,5,6}.limits.velocity_max_m_s: missing; ...".
std::vector<std::string> merge_per_joint_issues(const std::vector<std::string>& issues);

}  // namespace bolter::config::yaml
