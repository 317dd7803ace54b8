#pragma once
// Numerical design of the EI family (internal). Normalized to a design frequency of 1 rad/s.
#include <vector>

#include "bolter/shaping/shaper.hpp"

namespace bolter::shaping::detail {

// humps = 1 (EI, 3 impulses), 2 (two-hump EI, 4 impulses), 3 (three-hump EI, 5 impulses).
// Throws std::runtime_error if Newton continuation in zeta fails.
std::vector<Impulse> design_ei_normalized(int humps, double zeta, double tolerance);

}  // namespace bolter::shaping::detail
