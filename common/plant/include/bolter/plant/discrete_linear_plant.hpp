#pragma once
// Eq. 1's plant sampled with a zero-order hold on the input, exactly (matrix exponential):
//
//   state z = (x, v, a): x' = v, v' = a, a' = wh^2 (Kv u - v) - 2 zeta wh a
//   (the transfer function Kv / (s (s^2/wh^2 + 2 zeta s/wh + 1)) from u to x)
//   z_{k+1} = Ad z_k + Bd u_k,  [Ad Bd; 0 1] = exp([A B; 0 0] Ts)
//
// step(u) holds u over one sample and returns x at the end of it. Deterministic, no allocation,
// no state besides the object's.
#include <array>
#include <cmath>

#include "bolter/plant/linear_plant.hpp"

namespace bolter::plant {

class DiscreteLinearPlant {
 public:
  DiscreteLinearPlant() = default;
  // Throws std::invalid_argument for a bad plant or sample time.
  DiscreteLinearPlant(const LinearPlant& plant, double sample_time_s);

  double step(double u) noexcept {
    const std::array<double, 3> z = state_;
    for (int i = 0; i < 3; ++i) {
      const double v =
          ad_[3 * i] * z[0] + ad_[3 * i + 1] * z[1] + ad_[3 * i + 2] * z[2] + bd_[i] * u;
      // At rest v and a decay towards zero; below 1e-200 they are set to zero rather than run
      // through (several times slower) subnormal arithmetic. Deterministic, far below any signal.
      state_[i] = std::abs(v) < 1e-200 ? 0.0 : v;
    }
    return state_[0];
  }

  void reset(double position = 0.0) noexcept { state_ = {position, 0.0, 0.0}; }
  void set_state(const std::array<double, 3>& z) noexcept { state_ = z; }

  double position() const noexcept { return state_[0]; }
  double velocity() const noexcept { return state_[1]; }
  double acceleration() const noexcept { return state_[2]; }
  const std::array<double, 3>& state() const noexcept { return state_; }
  const std::array<double, 9>& ad() const noexcept { return ad_; }  // row-major
  const std::array<double, 3>& bd() const noexcept { return bd_; }
  double sample_time() const noexcept { return sample_time_; }
  const LinearPlant& plant() const noexcept { return plant_; }

 private:
  LinearPlant plant_{};
  double sample_time_ = 0.0;
  std::array<double, 9> ad_{};
  std::array<double, 3> bd_{};
  std::array<double, 3> state_{};
};

}  // namespace bolter::plant
