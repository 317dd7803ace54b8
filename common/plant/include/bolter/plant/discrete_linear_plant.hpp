#pragma once
// Eq. 1's plant sampled with a zero-order hold on the input, exactly (matrix exponential):
//
//   state z = (x, v, a): x' = v, v' = a, a' = wh^2 (Kv u - v) - 2 zeta wh a
//   (the transfer function Kv / (s (s^2/wh^2 + 2 zeta s/wh + 1)) from u to x)
//   z_{k+1} = Ad z_k + Bd u_k,  [Ad Bd; 0 1] = exp([A B; 0 0] Ts)
//
// step(u) holds u over one sample and returns x at the end of it. Deterministic, no allocation,
// no state besides the object's.
//
// With a load path (load.hpp: eq. 1's load term, compliance c = K_ce/A^2, lead T = V_t/(4 beta_e
// K_ce)) step(u, f) also holds the force f (N, positive extends) over the sample:
//   a' = wh^2 (Kv u + c f - v) - 2 zeta wh a + wh^2 c T f'
// The f' term of a staircase force is an impulse at each change, so a jumps by wh^2 c T (f -
// f_prev) before the sample (exact); the held part enters through a second ZOH column Bf.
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

  // Sets the load path; throws std::invalid_argument unless both are finite and >= 0.
  void set_load_path(double compliance_m_s_n, double lead_s);
  double step(double u, double force_n) noexcept {
    if (force_n != force_) {
      state_[2] += jump_ * (force_n - force_);
      force_ = force_n;
    }
    const std::array<double, 3> z = state_;
    for (int i = 0; i < 3; ++i) {
      const double v = ad_[3 * i] * z[0] + ad_[3 * i + 1] * z[1] + ad_[3 * i + 2] * z[2] +
                       bd_[i] * u + bf_[i] * force_n;
      state_[i] = std::abs(v) < 1e-200 ? 0.0 : v;
    }
    return state_[0];
  }
  // The force the next step(u, f) compares with (the force the plant has been holding); reset()
  // keeps it, so a plant that starts loaded starts without a jump.
  void set_force(double force_n) noexcept { force_ = force_n; }
  double force() const noexcept { return force_; }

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
  std::array<double, 3> bf_{};  // ZOH column of the held force
  double jump_ = 0.0;           // wh^2 c T
  double force_ = 0.0;
};

}  // namespace bolter::plant
