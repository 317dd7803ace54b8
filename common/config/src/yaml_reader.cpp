// The generic layered-YAML reader (yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace bolter::config::yaml {
namespace {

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

std::string missing_message(const Layers& ls) {
  std::string where;
  for (auto it = ls.paths.rbegin(); it != ls.paths.rend(); ++it) {
    where += (where.empty() ? "" : " or ") + *it;
  }
  return "missing; set it in " + where;
}

}  // namespace

std::string join_path(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

void Ctx::error(const YAML::Node& node, const std::string& path, const std::string& problem) {
  // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on chains of
  // `"literal" + std::string` temporaries.
  std::string msg = file_;
  if (node.IsDefined() && node.Mark().line >= 0) {
    msg += ':';
    msg += std::to_string(node.Mark().line + 1);
  }
  msg += ": ";
  msg += path;
  if (node.IsDefined() && node.IsScalar()) {
    msg += " = ";
    msg += node.Scalar();
  }
  msg += ": ";
  msg += problem;
  add(msg);
}

void Ctx::key_error(const YAML::Node& key, const std::string& path, const std::string& problem) {
  std::string msg = file_;
  if (key.Mark().line >= 0) {
    msg += ':';
    msg += std::to_string(key.Mark().line + 1);
  }
  msg += ": ";
  msg += path;
  msg += ": ";
  msg += problem;
  add(msg);
}

void Ctx::error(const std::string& path, const std::string& problem) {
  add(file_ + ": " + path + ": " + problem);
}

void Ctx::add(std::string msg) {
  // Defaults are checked once per joint; report each problem once.
  if (std::find(issues_.begin(), issues_.end(), msg) == issues_.end()) {
    issues_.push_back(std::move(msg));
  }
}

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

std::optional<Found> find(const Layers& ls, std::string_view key) {
  for (const auto& l : ls.present) {
    const YAML::Node& map = l.node;
    const YAML::Node v = map[std::string(key)];
    if (v.IsDefined()) return Found{v, join_path(l.path, key)};
  }
  return std::nullopt;
}

void report_missing(Ctx& ctx, const Layers& ls, std::string_view key) {
  ctx.error(join_path(ls.paths.front(), key), missing_message(ls));
}

Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::span<const std::string_view> allowed) {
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

Layers child(Ctx& ctx, const Layers& ls, std::string_view key,
             std::initializer_list<std::string_view> allowed) {
  return child(ctx, ls, key, std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

std::optional<double> as_double(Ctx& ctx, const Found& f, const Range& range) {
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

std::optional<long long> as_int(Ctx& ctx, const Found& f, const Range& range) {
  long long v = 0;
  try {
    if (!f.node.IsScalar()) throw YAML::BadConversion(f.node.Mark());
    v = f.node.as<long long>();
  } catch (const YAML::Exception&) {
    ctx.error(f.node, f.path, "must be an integer");
    return std::nullopt;
  }
  if (!range.contains(static_cast<double>(v))) {
    ctx.error(f.node, f.path, "must be " + range.describe(true));
    return std::nullopt;
  }
  return v;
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

std::optional<int> as_choice(Ctx& ctx, const Found& f, std::span<const ChoiceName> choices) {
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

std::optional<double> as_value(Ctx& ctx, const Found& f, const ParamInfo& info, double ts) {
  switch (info.type) {
    case ParamType::kNumber:
      return as_double(ctx, f, info.range.at(ts));
    case ParamType::kInteger:
      if (const auto v = as_int(ctx, f, info.range.at(ts))) return static_cast<double>(*v);
      return std::nullopt;
    case ParamType::kBool:
      if (const auto v = as_bool(ctx, f)) return *v ? 1.0 : 0.0;
      return std::nullopt;
    case ParamType::kChoice:
      if (const auto v = as_choice(ctx, f, info.choices)) return static_cast<double>(*v);
      return std::nullopt;
    case ParamType::kText:
      break;
  }
  return std::nullopt;
}

bool valid_identifier(const std::string& s, std::size_t max_len, bool allow_dash) {
  if (s.empty() || s.size() > max_len || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || (allow_dash && c == '-');
  });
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

}  // namespace bolter::config::yaml
