#include "discrete_options.hpp"

#include <algorithm>
#include <numbers>

namespace bolter::analyze {

controller::ControllerParams to_controller_params(const ControllerSpec& spec, double ts_s) {
  controller::ControllerParams p;
  p.gains = spec.gains;
  p.sample_time_s = ts_s;
  const auto& d = spec.discrete;
  auto& a = p.approximation;
  if (d.approx) a.method = *d.approx;
  if (d.order) a.order = *d.order;
  if (d.omega_low) a.omega_low = *d.omega_low;
  if (d.omega_high) {
    a.omega_high = *d.omega_high;
  } else {
    // Keep the default band inside the sampled band (Nyquist pi/Ts) so coarse Ts still work.
    a.omega_high = std::min(a.omega_high, 0.5 * std::numbers::pi / ts_s);
    if (a.omega_high <= a.omega_low) a.omega_low = a.omega_high / 1e4;
  }
  if (d.gl_memory) a.gl_memory = static_cast<std::size_t>(*d.gl_memory);
  if (d.u_min) p.output_min = *d.u_min;
  if (d.u_max) p.output_max = *d.u_max;
  if (const auto error = controller::validate(p); !error.empty()) {
    throw SpecError("controller spec '" + spec.text + "' at Ts = " + std::to_string(ts_s) +
                    " s: " + error);
  }
  return p;
}

}  // namespace bolter::analyze
