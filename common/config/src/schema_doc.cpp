// The reference table of the joint parameters (PARAMETERS.md), generated from the schema.
#include <sstream>

#include "bolter/config/schema.hpp"

namespace bolter::config {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string type_of(const ParamInfo& p) {
  switch (p.type) {
    case ParamType::kNumber:
      return "number";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBool:
      return "bool";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kText:
      return "text";
  }
  return "?";
}

std::string range_of(const ParamInfo& p) {
  switch (p.type) {
    case ParamType::kNumber:
      return p.range.notation();
    case ParamType::kInteger:
      return p.range.notation(true);
    case ParamType::kBool:
      return "true \\| false";
    case ParamType::kChoice: {
      std::string out;
      for (const auto& c : p.choices)
        out += (out.empty() ? "`" : " \\| `") + std::string(c.name) + "`";
      return out;
    }
    case ParamType::kText:
      return "";
  }
  return "";
}

std::string default_of(const ParamInfo& p) {
  std::string value;
  if (p.has_default()) {
    if (p.type == ParamType::kChoice) {
      value = std::string(p.choice_name(static_cast<int>(p.default_value)));
    } else if (p.type == ParamType::kBool) {
      value = p.default_value != 0.0 ? "true" : "false";
    } else {
      value = num(p.default_value);
    }
  }
  std::string note(p.default_note);
  if (value.empty())
    return p.need == Need::kRequired ? (note.empty() ? "required" : "required (" + note + ")")
                                     : note;
  return note.empty() ? value : value + " (" + note + ")";
}

std::string laws_of(unsigned laws) {
  if (laws == kAllLaws) return "";
  std::string out;
  const std::pair<unsigned, const char*> names[] = {
      {kPd, "pd"}, {kPid, "pid"}, {kFoPd, "fopd"}, {kFoPid, "fopid"}};
  for (const auto& [bit, name] : names) {
    if (laws & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  }
  return " (" + out + " only)";
}

}  // namespace

std::string schema_markdown() {
  std::ostringstream out;
  out << "# Joint parameters\n\n"
         "Generated from the schema (common/config/src/schema.cpp) by `bolter-config-schema`; "
         "the test\n`bolter_config_schema_doc` fails when this file differs from its output. "
         "Each key is\nwritten under `defaults:` or `joints.N:` (see README.md). Ts is "
         "`sample_time_s`.\n\n"
         "| key | type | unit | range | default | description |\n"
         "|---|---|---|---|---|---|\n";
  auto row = [&out](const ParamInfo& p) {
    out << "| `" << p.path() << "` | " << type_of(p) << " | " << p.unit << " | " << range_of(p)
        << " | " << default_of(p) << " | " << p.doc << laws_of(p.laws) << " |\n";
  };
  for (const auto& p : joint_schema()) row(p);
  out << "\n## Planner\n\n"
         "The file's top-level `planner:` section (not per joint), read by bolter-planner.\n\n"
         "| key | type | unit | range | default | description |\n"
         "|---|---|---|---|---|---|\n";
  for (const auto& p : planner_schema()) row(p);
  out << "\n## Gravity\n\n"
         "The file's top-level `gravity:` section (the whole boom, not per joint), read by "
         "bolter-plant-emulator,\nwhich needs the boom's geometry file (`--geometry`) when "
         "bit_mass_kg is above 0.\n\n"
         "| key | type | unit | range | default | description |\n"
         "|---|---|---|---|---|---|\n";
  for (const auto& p : gravity_schema()) row(p);
  return out.str();
}

}  // namespace bolter::config
