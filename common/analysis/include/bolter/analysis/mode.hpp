#pragma once
// The dominant oscillatory mode of a closed loop, from its exact characteristic roots, so that an
// input shaper can be designed on the loop it actually shapes ("auto").
#include <optional>
#include <vector>

#include "bolter/analysis/loop.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::analysis {

struct OscillatoryMode {
  Complex root;                // p = -zeta wn + j wn sqrt(1 - zeta^2), Im p > 0
  double omega_n_rad_s = 0.0;  // |p|
  double zeta = 0.0;           // -Re p / |p|
  double step_residue = 0.0;   // 2 |Res_p Y|: amplitude of this mode in the unit-step response
};

// Every complex pair on the principal sheet (Im p > 0 representative), least damped first.
std::vector<OscillatoryMode> oscillatory_modes(const LinearPlant& plant,
                                               const ControllerGains& gains);

// The least-damped complex pair; empty when the loop has no complex poles. Throws
// std::invalid_argument when the loop is unstable (no meaningful shaping mode).
std::optional<OscillatoryMode> dominant_oscillatory_mode(const LinearPlant& plant,
                                                         const ControllerGains& gains);

// "auto:<type>": the shaper of that type designed on the dominant mode. Throws
// std::invalid_argument when there is no oscillatory mode or the loop is unstable.
shaping::Shaper design_shaper_for_loop(const LinearPlant& plant, const ControllerGains& gains,
                                       shaping::ShaperType type,
                                       double tolerance = shaping::kDefaultEiTolerance);

}  // namespace bolter::analysis
