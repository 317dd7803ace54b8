#pragma once
// From a parsed controller spec to the discrete controller's parameters at sample time Ts.
#include "bolter/controller/controller_params.hpp"
#include "specs.hpp"

namespace bolter::analyze {

// Fields the spec leaves unset keep ControllerParams' defaults, except that the Oustaloup band's
// upper edge is lowered to pi / (2 Ts) when the default would lie above the sampled band.
// Throws SpecError with common/controller's validation message when the result is invalid.
controller::ControllerParams to_controller_params(const ControllerSpec& spec, double ts_s);

}  // namespace bolter::analyze
