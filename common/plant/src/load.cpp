#include "bolter/plant/load.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

#include "bolter/plant/hydraulic_params.hpp"

namespace bolter::plant {

namespace {
[[noreturn]] void fail(const char* what, double v) {
  std::ostringstream s;
  s << "load: " << what << ", got " << v;
  throw std::invalid_argument(s.str());
}
}  // namespace

void validate(const LoadSpec& l) {
  if (!std::isfinite(l.force_n)) fail("force_n must be finite", l.force_n);
  if (!std::isfinite(l.step_force_n)) fail("step_force_n must be finite", l.step_force_n);
  if (!(std::isfinite(l.step_time_s) && l.step_time_s >= 0.0))
    fail("step_time_s must be finite and >= 0", l.step_time_s);
  if (!(std::isfinite(l.payload_mass_kg) && l.payload_mass_kg >= 0.0))
    fail("payload_mass_kg must be finite and >= 0", l.payload_mass_kg);
}

LinearLoadPath linear_load_path(const LinearPlant& plant, double moving_mass_kg) {
  validate(plant);
  if (!(std::isfinite(moving_mass_kg) && moving_mass_kg > 0.0)) {
    fail("the moving mass must be finite and > 0", moving_mass_kg);
  }
  LinearLoadPath path;
  path.compliance_m_s_n = 2.0 * plant.zeta_h / (plant.omega_h * moving_mass_kg);
  path.lead_s = 1.0 / (2.0 * plant.zeta_h * plant.omega_h);
  return path;
}

LinearPlant at_moving_mass(const LinearPlant& plant, double moving_mass_kg, double mass_kg) {
  validate(plant);
  if (!(std::isfinite(moving_mass_kg) && moving_mass_kg > 0.0)) {
    fail("the moving mass must be finite and > 0", moving_mass_kg);
  }
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) {
    fail("the new moving mass must be finite and > 0", mass_kg);
  }
  const double ratio = moving_mass_kg / mass_kg;
  LinearPlant p = plant;
  p.omega_h = plant.omega_h * std::sqrt(ratio);
  p.zeta_h = plant.zeta_h / std::sqrt(ratio);
  return p;
}

LinearPlant with_payload(const LinearPlant& plant, double moving_mass_kg, double payload_kg) {
  if (!(std::isfinite(payload_kg) && payload_kg >= 0.0)) {
    fail("payload_mass_kg must be finite and >= 0", payload_kg);
  }
  return at_moving_mass(plant, moving_mass_kg, moving_mass_kg + payload_kg);
}

NonlinearCylinderParams with_load(NonlinearCylinderParams p, const LoadSpec& load) {
  validate(load);
  p.mass_kg += load.payload_mass_kg;
  p.external_force_n += load.force_n;
  return p;
}

}  // namespace bolter::plant
