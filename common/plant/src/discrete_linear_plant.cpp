#include "bolter/plant/discrete_linear_plant.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "bolter/plant/hydraulic_params.hpp"

namespace bolter::plant {

DiscreteLinearPlant::DiscreteLinearPlant(const LinearPlant& plant, double sample_time_s)
    : plant_(plant), sample_time_(sample_time_s) {
  validate(plant);
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0.0)) {
    throw std::invalid_argument("discrete plant: sample_time_s must be finite and > 0, got " +
                                std::to_string(sample_time_s));
  }
  const double wh = plant.omega_h;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 1) = -wh * wh;
  m(2, 2) = -2.0 * plant.zeta_h * wh;
  m(2, 3) = wh * wh * plant.velocity_gain;
  const Eigen::Matrix4d e = (m * sample_time_s).exp();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) ad_[3 * i + j] = e(i, j);
    bd_[i] = e(i, 3);
  }
}

void DiscreteLinearPlant::set_load_path(double compliance_m_s_n, double lead_s) {
  if (!(std::isfinite(compliance_m_s_n) && compliance_m_s_n >= 0.0)) {
    throw std::invalid_argument("discrete plant: load compliance must be finite and >= 0, got " +
                                std::to_string(compliance_m_s_n));
  }
  if (!(std::isfinite(lead_s) && lead_s >= 0.0)) {
    throw std::invalid_argument("discrete plant: load lead must be finite and >= 0, got " +
                                std::to_string(lead_s));
  }
  const double wh = plant_.omega_h;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 1) = -wh * wh;
  m(2, 2) = -2.0 * plant_.zeta_h * wh;
  m(2, 3) = wh * wh * compliance_m_s_n;
  const Eigen::Matrix4d e = (m * sample_time_).exp();
  for (int i = 0; i < 3; ++i) bf_[i] = e(i, 3);
  jump_ = wh * wh * compliance_m_s_n * lead_s;
}

}  // namespace bolter::plant
