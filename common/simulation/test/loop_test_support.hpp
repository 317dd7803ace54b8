#pragma once
// The plant and laws the sampled-loop tests share.
#include "bolter/controller/gains.hpp"
#include "bolter/plant/linear_plant.hpp"

namespace bolter::simulation::test_support {

// Eq. 1 with the paper's coefficients: Kv = 45.1 (m/s per unit command), wh = sqrt(436.81) =
// 20.9 rad/s, zh = 0.04 wh / 2 = 0.418.
inline plant::LinearPlant paper_plant() {
  return plant::LinearPlant::from_coefficients(45.1, 1.0 / 436.81, 0.04);
}

// A well-damped integer PD on eq. 1: Kp Kv = 13.5 1/s; at w = 10 rad/s the plant lags 117 deg and
// the PD leads atan(0.5) = 27 deg, so the phase margin is near 90 deg (checked by the stability
// analysis in each test that relies on it).
inline controller::ControllerGains test_pd() {
  controller::ControllerGains g;
  g.type = controller::ControllerType::kPd;
  g.kp = 0.3;
  g.kd = 0.05;
  return g;
}

// An FO-PD with mu in (1, 2) like the flat-phase designs for this plant.
inline controller::ControllerGains test_fopd() {
  controller::ControllerGains g;
  g.type = controller::ControllerType::kFoPd;
  g.kp = 0.5;
  g.kd = 0.006;
  g.mu = 1.7;
  return g;
}

}  // namespace bolter::simulation::test_support
