// What the tests of runs changed while they ran share: a deployment of tests/recorder/deployments
// made runnable from a scratch directory, and the services' answers to a change read straight
// from a recording's rows.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "../../services/recorder/test/process_support.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::recorder::testing {

// tests/recorder/deployments/NAME.yaml written to dir/NAME.yaml with the paths it names relative
// to itself (itself, the recorder's Cyclone configuration, the parameter file) made absolute, and
// the parameter file replaced by `params`.
inline std::filesystem::path relocated_deployment(const std::filesystem::path& source_dir,
                                                  const std::string& name,
                                                  const std::filesystem::path& params,
                                                  const std::filesystem::path& dir) {
  const std::string self = fmt::format("tests/recorder/deployments/{}.yaml", name);
  auto yaml = slurp(source_dir / self);
  for (const std::string& rel :
       {self, std::string("services/recorder/dds/cyclonedds-recorder.xml")}) {
    const auto pos = yaml.find(rel);
    EXPECT_NE(pos, std::string::npos) << rel;
    if (pos != std::string::npos) yaml.replace(pos, rel.size(), (source_dir / rel).string());
  }
  const std::string rel_params = "../../../deploy/params/joints.yaml";
  const auto pos = yaml.find(rel_params);
  EXPECT_NE(pos, std::string::npos) << rel_params;
  if (pos != std::string::npos) yaml.replace(pos, rel_params.size(), params.string());
  const auto out = dir / (name + ".yaml");
  std::ofstream(out) << yaml;
  return out;
}

struct ChangeAnswer {
  std::uint64_t id = 0, tick = 0;
  bolter::msg::ChangeResult result = bolter::msg::CHANGE_NONE;
  std::string reason;
};

// The first answer of `joint` with `result` on a status topic (ControllerStatus, ShaperStatus,
// PlantStatus: each carries joint and change_* fields).
template <class Status>
std::optional<ChangeAnswer> first_change_answer(const std::filesystem::path& file,
                                                const std::string& topic, int joint,
                                                bolter::msg::ChangeResult result) {
  const BagReader bag(file);
  const auto* t = bag.find_topic(topic);
  if (!t) return std::nullopt;
  SampleFilter f;
  f.topic_ids = {t->id};
  std::optional<ChangeAnswer> out;
  bag.for_each_sample(f, [&](const SampleView& v) {
    Status s;
    if (decode(v.data, s) && s.joint() == joint && s.change_result() == result)
      out = ChangeAnswer{s.change_id(), s.change_tick(), s.change_result(),
                         s.change_reason().to_string()};
    return !out;
  });
  return out;
}

}  // namespace bolter::recorder::testing
