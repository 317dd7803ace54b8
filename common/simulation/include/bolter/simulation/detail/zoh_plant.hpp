#pragma once
// Exact zero-order-hold discretization of eq. 1, G(s) = Kv / (s (s^2/wh^2 + 2 zeta s/wh + 1)),
// in the state x = (y, dy/dt, d2y/dt2):
//   dx/dt = A x + B u,  A = [[0, 1, 0], [0, 0, 1], [0, -wh^2, -2 zeta wh]],  B = [0, 0, Kv wh^2]
//   x_{k+1} = Ad x_k + Bd u_k,  [Ad Bd; 0 1] = expm([A B; 0 0] Ts)   (Van Loan).
#include <array>

#include "bolter/plant/linear_plant.hpp"

namespace bolter::simulation::detail {

class ZohPlant {
 public:
  ZohPlant() = default;
  // Throws std::invalid_argument for a non-finite or non-positive Kv, wh, zeta or Ts.
  ZohPlant(const plant::LinearPlant& plant, double ts_s);

  void reset(double position) noexcept { x_ = {position, 0.0, 0.0}; }
  void step(double u) noexcept;
  double position() const noexcept { return x_[0]; }
  const std::array<double, 3>& state() const noexcept { return x_; }
  const std::array<std::array<double, 3>, 3>& ad() const noexcept { return ad_; }
  const std::array<double, 3>& bd() const noexcept { return bd_; }

 private:
  std::array<std::array<double, 3>, 3> ad_{};
  std::array<double, 3> bd_{};
  std::array<double, 3> x_{};
};

}  // namespace bolter::simulation::detail
