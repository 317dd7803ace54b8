#include "deployed.hpp"

#include <fmt/format.h>

#include "bolter/config/params.hpp"
#include "evaluate.hpp"

namespace bolter::analyze {

std::optional<DeployedJoint> deployed_joint(const JointSelection& sel,
                                            services::WithShaper shaper) {
  if (!sel.params && !sel.joint) return std::nullopt;
  if (!sel.params) throw SpecError("--joint needs --params FILE (the joint's parameter file)");
  if (!sel.joint) throw SpecError("--params needs --joint ID|NAME (which of its joints)");
  config::Params params;
  try {
    params = config::load_params(*sel.params);
  } catch (const config::ConfigError& e) {
    throw SpecError(e.what());
  }
  const auto id = params.find_joint(*sel.joint);
  if (!id) {
    std::string names;
    for (const auto& j : params.joints)
      names += fmt::format("{}{} {}", names.empty() ? "" : ", ", j.id, j.name);
    throw SpecError(fmt::format("--joint '{}': {} has no joint with this id or name ({})",
                                *sel.joint, *sel.params, names));
  }
  const auto& joint = params.joint(*id);
  DeployedJoint out;
  try {
    out.setup = services::joint_setup(joint, shaper);
  } catch (const services::SetupError& e) {
    throw SpecError(e.what());
  }
  out.label = fmt::format("joint {} '{}' of {}", joint.id, joint.name, *sel.params);
  out.model = out.setup.model == config::PlantModel::kLinear
                  ? "linear"
                  : "nonlinear (its small-signal model at mid-stroke)";
  return out;
}

ControllerSpec controller_spec_of(const DeployedJoint& joint) {
  ControllerSpec spec;
  spec.gains = joint.setup.controller.gains;
  spec.text = controller_spec_string(spec.gains);
  return spec;
}

}  // namespace bolter::analyze
