#pragma once
// The sections of one joint (plant, controller, shaper, limits, timeouts), each read from the
// schema's entries, with the cross-checks between their values.
#include <string_view>
#include <vector>

#include "bolter/config/params.hpp"
#include "yaml_reader.hpp"

namespace bolter::config::sections {

// Joint `id` from its layers (joints.N over defaults).
JointConfig parse_joint(yaml::Ctx& ctx, int id, const yaml::Layers& layers);
// The keys of defaults (joint == false) or of joints.N (which may also hold a name).
std::vector<std::string_view> joint_keys(bool joint);

}  // namespace bolter::config::sections
