#include "bolter/simulation/detail/zoh_plant.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace bolter::simulation::detail {

ZohPlant::ZohPlant(const plant::LinearPlant& p, double ts_s) {
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                  std::to_string(v));
    }
  };
  positive(p.velocity_gain, "plant velocity_gain");
  positive(p.omega_h, "plant omega_h");
  positive(p.zeta_h, "plant zeta_h");
  positive(ts_s, "sample time");
  const double wh = p.omega_h;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 1) = -wh * wh;
  m(2, 2) = -2.0 * p.zeta_h * wh;
  m(2, 3) = p.velocity_gain * wh * wh;
  const Eigen::Matrix4d e = (m * ts_s).exp();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      ad_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = e(i, j);
    bd_[static_cast<std::size_t>(i)] = e(i, 3);
  }
  // A's first column is zero (position feeds nothing back), so Ad's is exactly (1, 0, 0): set it
  // so, making a plant at rest stay exactly at rest instead of drifting by rounding.
  ad_[0][0] = 1.0;
  ad_[1][0] = 0.0;
  ad_[2][0] = 0.0;
}

void ZohPlant::step(double u) noexcept {
  std::array<double, 3> next{};
  for (std::size_t i = 0; i < 3; ++i) {
    next[i] = ad_[i][0] * x_[0] + ad_[i][1] * x_[1] + ad_[i][2] * x_[2] + bd_[i] * u;
  }
  x_ = next;
}

}  // namespace bolter::simulation::detail
