#pragma once
// The pieces every section 3 tuner shares (tuning.cpp, tuning_integral.cpp; internal).
#include <string>

#include "bolter/analysis/loop.hpp"
#include "bolter/analysis/tuning.hpp"

namespace bolter::analysis::detail {

// The plant's phase and magnitude at w: arg G = -pi/2 - theta_p.
struct PlantPhase {
  double theta_p = 0.0;   // -(arg G + pi/2)
  double w_dtheta = 0.0;  // w dtheta_p / dw
  double dtheta = 0.0;    // dtheta_p / dw
  double magnitude = 0.0;
};
PlantPhase plant_phase(const LinearPlant& p, double w);

std::string num(double v, int precision = 4);

// Throws std::invalid_argument naming `who` for a crossover or phase margin out of range.
void check_spec(double w, double pm_deg, const char* who);

// The closed loop of p and g has no pole in the right half plane (exact, argument principle).
bool loop_stable(const LinearPlant& p, const ControllerGains& g);

// Achieved figures from the exact L(jw) of r.gains: the gain crossover nearest to w_cg, its phase
// margin, the phase slope there, and closed-loop stability.
void fill_achieved(const LinearPlant& p, double w_cg, TuningResult& r);

}  // namespace bolter::analysis::detail
