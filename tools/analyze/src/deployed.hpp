#pragma once
// `--params FILE --joint N`: a joint of a parameter file built exactly as the services build it
// (common/service's joint_setup): its design plant, its controller with the file's discrete
// realisation, sample time and output limits, and its shaper. bolter-analyze then analyses that
// joint instead of command-line specs.
#include <optional>
#include <string>

#include "bolter/services/joint_setup.hpp"
#include "specs.hpp"

namespace bolter::analyze {

struct JointSelection {
  std::optional<std::string> params;  // --params FILE
  std::optional<std::string> joint;   // --joint ID|NAME
};

struct DeployedJoint {
  services::JointSetup setup;
  std::string label;  // "joint 2 'boom_swing' of FILE"
  std::string model;  // "linear" or "nonlinear (its small-signal model at mid-stroke)"
};

// Empty when neither option is given; SpecError when only one is, when the file is invalid or
// the joint unknown. The shaper is built only when asked (an "auto" shaper needs a stable loop).
std::optional<DeployedJoint> deployed_joint(const JointSelection& selection,
                                            services::WithShaper shaper);

// The controller spec that stands for the joint's gains in reports ("fopd:kp=..,...").
ControllerSpec controller_spec_of(const DeployedJoint& joint);

}  // namespace bolter::analyze
