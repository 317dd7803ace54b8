// What the parameter-file tests share: a minimal valid file to vary, the parse that collects
// the issues, and a matcher for one issue.
#pragma once

#include <gmock/gmock.h>

#include <string>
#include <vector>

#include "bolter/config/params.hpp"

namespace bolter::config {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr const char* kFile = "joints.yaml";

// Limits written once in the defaults of most test files.
constexpr const char* kLimits = R"(
  limits:
    position_min_m: 0.0
    position_max_m: 1.0
    velocity_max_m_s: 0.2
    acceleration_max_m_s2: 1.0
    stop_deceleration_m_s2: 2.0
)";

constexpr const char* kFopdController = R"(
  controller:
    type: fopd
    gains: {kp: 0.2, kd: 0.1, mu: 0.5}
)";

// A valid file: defaults with the given controller block (and the limits above), then `rest`.
inline std::string file_with(const std::string& controller, const std::string& rest = "") {
  return "defaults:" + controller + kLimits + rest;
}
inline std::string valid_file(const std::string& rest = "") {
  return file_with(kFopdController, rest);
}

// The issues parsing `text` reports (empty when it parses).
inline std::vector<std::string> issues_of(const std::string& text) {
  try {
    parse_params(text, kFile);
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

MATCHER_P(HasIssue, substring, "has an issue containing \"" + std::string(substring) + "\"") {
  for (const auto& i : arg) {
    if (i.find(substring) != std::string::npos) return true;
  }
  *result_listener << "issues:";
  for (const auto& i : arg) *result_listener << "\n  " << i;
  return false;
}

}  // namespace bolter::config
