#include "bolter/analysis/mode.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bolter/analysis/stability.hpp"

namespace bolter::analysis {

std::vector<OscillatoryMode> oscillatory_modes(const LinearPlant& plant,
                                               const ControllerGains& gains) {
  const FractionalPolynomial q = characteristic_function(plant, gains);
  const FractionalPolynomial n = closed_loop_numerator(plant, gains);
  std::vector<OscillatoryMode> modes;
  for (const auto& p : find_roots(q)) {
    if (!(p.imag() > 0.0)) continue;
    OscillatoryMode m;
    m.root = p;
    m.omega_n_rad_s = std::abs(p);
    m.zeta = -p.real() / std::abs(p);
    m.step_residue = 2.0 * std::abs(n.evaluate(p) / (p * q.derivative(p)));
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(),
            [](const OscillatoryMode& a, const OscillatoryMode& b) { return a.zeta < b.zeta; });
  return modes;
}

std::optional<OscillatoryMode> dominant_oscillatory_mode(const LinearPlant& plant,
                                                         const ControllerGains& gains) {
  const ZeroCount c = count_rhp_zeros(characteristic_function(plant, gains));
  if (c.zeros != 0 || c.zero_on_contour) {
    throw std::invalid_argument("dominant_oscillatory_mode: the closed loop is not stable (" +
                                std::to_string(c.zeros) + " right-half-plane poles)");
  }
  const auto modes = oscillatory_modes(plant, gains);
  if (modes.empty()) return std::nullopt;
  return modes.front();
}

shaping::Shaper design_shaper_for_loop(const LinearPlant& plant, const ControllerGains& gains,
                                       shaping::ShaperType type, double tolerance) {
  const auto mode = dominant_oscillatory_mode(plant, gains);
  if (!mode) {
    throw std::invalid_argument(
        "design_shaper_for_loop: the closed loop has no oscillatory (complex) pole to shape");
  }
  return shaping::design_shaper(type, mode->omega_n_rad_s, mode->zeta, tolerance);
}

}  // namespace bolter::analysis
