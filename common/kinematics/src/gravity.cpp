#include "bolter/kinematics/gravity.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::kinematics {

Extensions gravity_rod_forces(const Boom& boom, const Extensions& s, double mass_kg,
                              double gravity_m_s2) {
  if (!(std::isfinite(mass_kg) && mass_kg >= 0.0)) {
    throw std::invalid_argument("gravity: the mass must be finite and >= 0 kg, got " +
                                std::to_string(mass_kg));
  }
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 >= 0.0)) {
    throw std::invalid_argument("gravity: g must be finite and >= 0 m/s^2, got " +
                                std::to_string(gravity_m_s2));
  }
  const ForwardResult f = boom.forward_with_jacobian(s);
  const double weight_z = -mass_kg * gravity_m_s2;
  Extensions out{};
  // J_p^T (0, 0, W_z): only the z row of the position Jacobian.
  for (int i = 0; i < kJointCount; ++i) out[i] = weight_z * f.jacobian(2, i);
  return out;
}

}  // namespace bolter::kinematics
