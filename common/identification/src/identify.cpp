#include "bolter/identification/identify.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "bolter/plant/discrete_linear_plant.hpp"

namespace bolter::identification {
namespace {

// Parameters of the output-error fit: ln Kv, ln wh, ln zeta (positive by construction, and
// relative steps), then the initial state x0 (m), v0 (m/s), a0 (m/s^2).
constexpr int kParams = 6;
using Params = Eigen::Matrix<double, kParams, 1>;

plant::LinearPlant to_plant(const Params& p) {
  return {std::exp(p(0)), std::exp(p(1)), std::exp(p(2))};
}

// The model's output for the recorded input; false if the parameters are not a valid plant.
bool simulate(const Params& p, const Record& r, Eigen::VectorXd& out) {
  const plant::LinearPlant lp = to_plant(p);
  if (!(std::isfinite(lp.velocity_gain) && std::isfinite(lp.omega_h) && std::isfinite(lp.zeta_h) &&
        lp.velocity_gain > 0 && lp.omega_h > 0 && lp.zeta_h > 0)) {
    return false;
  }
  plant::DiscreteLinearPlant d(lp, r.sample_time_s);
  d.set_state({p(3), p(4), p(5)});
  const std::size_t n = r.y.size();
  out.resize(static_cast<Eigen::Index>(n));
  out(0) = p(3);
  for (std::size_t k = 0; k + 1 < n; ++k) out(static_cast<Eigen::Index>(k + 1)) = d.step(r.u[k]);
  return out.allFinite();
}

double cost(const Params& p, const Record& r, const Eigen::VectorXd& y) {
  Eigen::VectorXd yh;
  if (!simulate(p, r, yh)) return std::numeric_limits<double>::infinity();
  return (y - yh).squaredNorm();
}

Eigen::MatrixXd jacobian(const Params& p, const Record& r, const Eigen::VectorXd& y0) {
  Eigen::MatrixXd j(y0.size(), kParams);
  Eigen::VectorXd a, b;
  for (int i = 0; i < kParams; ++i) {
    Params q = p;
    if (i < 3) {  // central difference in the log parameters
      const double h = 1e-6;
      q(i) = p(i) + h;
      simulate(q, r, a);
      q(i) = p(i) - h;
      simulate(q, r, b);
      j.col(i) = (a - b) / (2.0 * h);
    } else {  // the output is linear in the initial state: a unit step is exact
      q(i) = p(i) + 1.0;
      simulate(q, r, a);
      j.col(i) = a - y0;
    }
  }
  return j;
}

// Continuous (wh, zeta) from the discrete pole pair z^2 + a1 z + a2; false if not a stable pair.
bool poles_to_mode(double a1, double a2, double ts, double& wh, double& zeta) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(a1 * a1 - 4.0 * a2, 0.0));
  const std::complex<double> z1 = 0.5 * (-a1 + disc), z2 = 0.5 * (-a1 - disc);
  if (std::abs(z1) >= 1.0 || std::abs(z2) >= 1.0 || std::abs(z1) == 0.0 || std::abs(z2) == 0.0) {
    return false;
  }
  const std::complex<double> s1 = std::log(z1) / ts, s2 = std::log(z2) / ts;
  // s1 s2 = wh^2 and s1 + s2 = -2 zeta wh for a complex pair and for two real poles alike.
  const double w2 = (s1 * s2).real(), sum = (s1 + s2).real();
  if (!(w2 > 0.0) || !(sum < 0.0)) return false;
  wh = std::sqrt(w2);
  zeta = -sum / (2.0 * wh);
  return std::isfinite(wh) && std::isfinite(zeta);
}

// Least squares of the difference equation with the pole at z = 1 factored out (dy = y_k -
// y_{k-1}): dy_k = -a1 dy_{k-1} - a2 dy_{k-2} + b1 u_{k-1} + b2 u_{k-2} + b3 u_{k-3}.
bool arx_start(const Record& r, Params& p) {
  const auto n = static_cast<Eigen::Index>(r.y.size());
  Eigen::MatrixXd phi(n - 3, 5);
  Eigen::VectorXd rhs(n - 3);
  auto dy = [&](Eigen::Index k) { return r.y[k] - r.y[k - 1]; };
  for (Eigen::Index k = 3; k < n; ++k) {
    phi.row(k - 3) << -dy(k - 1), -dy(k - 2), r.u[k - 1], r.u[k - 2], r.u[k - 3];
    rhs(k - 3) = dy(k);
  }
  const Eigen::VectorXd th = phi.colPivHouseholderQr().solve(rhs);
  double wh = 0, zeta = 0;
  if (!th.allFinite() || !poles_to_mode(th(0), th(1), r.sample_time_s, wh, zeta)) return false;
  const double kv = (th(2) + th(3) + th(4)) / ((1.0 + th(0) + th(1)) * r.sample_time_s);
  if (!(kv > 0.0) || !std::isfinite(kv)) return false;
  p << std::log(kv), std::log(wh), std::log(zeta), r.y[0], dy(1) / r.sample_time_s, 0.0;
  return true;
}

// Kv, x0 and v0 by linear least squares for a given mode (the output is linear in them, up to
// the short transient of v0); false if the best Kv is not positive.
bool grid_point(const Record& r, const Eigen::VectorXd& y, double wh, double zeta, Params& p) {
  Params unit = Params::Zero();
  unit << 0.0, std::log(wh), std::log(zeta), 0.0, 0.0, 0.0;
  Eigen::VectorXd resp;
  if (!simulate(unit, r, resp)) return false;
  Eigen::MatrixXd a(y.size(), 3);
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    a.row(k) << resp(k), 1.0, static_cast<double>(k) * r.sample_time_s;
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
  if (!(c(0) > 0.0) || !c.allFinite()) return false;
  p << std::log(c(0)), std::log(wh), std::log(zeta), c(1), c(2), 0.0;
  return true;
}

void validate_record(const Record& r) {
  if (!(std::isfinite(r.sample_time_s) && r.sample_time_s > 0.0)) {
    throw std::invalid_argument("identification: sample_time_s must be finite and > 0, got " +
                                std::to_string(r.sample_time_s));
  }
  if (r.u.size() != r.y.size()) {
    throw std::invalid_argument("identification: " + std::to_string(r.u.size()) +
                                " valve commands but " + std::to_string(r.y.size()) +
                                " positions (one of each per sample)");
  }
  if (r.y.size() < 50) {
    throw std::invalid_argument("identification: " + std::to_string(r.y.size()) +
                                " samples; at least 50 are needed");
  }
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    if (!std::isfinite(r.u[k]) || !std::isfinite(r.y[k])) {
      throw std::invalid_argument("identification: non-finite value at sample " +
                                  std::to_string(k));
    }
  }
}

Interval interval(double log_value, double log_se, double z) {
  return {std::exp(log_value), std::exp(log_value - z * log_se), std::exp(log_value + z * log_se),
          log_se};
}

}  // namespace

Estimate identify_linear(const Record& r, const Options& o) {
  validate_record(r);
  Estimate e;
  e.samples = r.y.size();
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(r.y.data(), e.samples);
  const double y_std = std::sqrt((y.array() - y.mean()).square().mean());
  double u_max = 0.0;
  for (double v : r.u) u_max = std::max(u_max, std::abs(v));
  if (u_max == 0.0) {
    e.message = "no valve input in the record: nothing to identify";
    return e;
  }
  if (!(y_std > 0.0)) {
    e.message = "the joint did not move in the record: nothing to identify";
    return e;
  }

  // Starting values: the ARX fit and a coarse grid (modes below the Nyquist frequency).
  Params best = Params::Zero();
  double best_cost = std::numeric_limits<double>::infinity();
  auto consider = [&](const Params& p) {
    const double c = cost(p, r, y);
    if (c < best_cost) {
      best_cost = c;
      best = p;
    }
  };
  Params p = Params::Zero();
  if (arx_start(r, p)) consider(p);
  const double nyquist = M_PI / r.sample_time_s;
  for (double wh = 1.0; wh < 0.5 * nyquist; wh *= 1.8) {
    for (double zeta : {0.05, 0.2, 0.5, 1.0}) {
      if (grid_point(r, y, wh, zeta, p)) consider(p);
    }
  }
  if (!std::isfinite(best_cost)) {
    e.message = "no starting model fits the record (input and output not related as eq. 1)";
    return e;
  }

  // Levenberg-Marquardt on the output error, columns scaled to unit norm.
  p = best;
  double c = best_cost, lambda = 1e-3;
  Eigen::VectorXd yh;
  for (e.iterations = 0; e.iterations < o.max_iterations; ++e.iterations) {
    simulate(p, r, yh);
    const Eigen::MatrixXd j = jacobian(p, r, yh);
    const Eigen::VectorXd d = j.colwise().norm().transpose().cwiseMax(1e-300);
    const Eigen::MatrixXd js = j * d.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd h = js.transpose() * js;
    const Eigen::VectorXd g = js.transpose() * (y - yh);
    bool improved = false;
    Params step = Params::Zero();
    while (lambda < 1e12) {
      const Eigen::MatrixXd m = h + lambda * Eigen::MatrixXd::Identity(kParams, kParams);
      step = m.ldlt().solve(g).cwiseQuotient(d);
      const double cn = cost(p + step, r, y);
      if (cn < c) {
        improved = true;
        const double rel = (c - cn) / std::max(c, 1e-300);
        p += step;
        c = cn;
        lambda = std::max(lambda / 10.0, 1e-12);
        if (rel < 1e-12 || step.head<3>().cwiseAbs().maxCoeff() < 1e-12) lambda = 1e13;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved || lambda >= 1e12) break;
  }

  // Statistics at the optimum.
  simulate(p, r, yh);
  const Eigen::MatrixXd j = jacobian(p, r, yh);
  const Eigen::VectorXd res = y - yh;
  const auto n = static_cast<double>(e.samples);
  const double sigma2 = res.squaredNorm() / (n - kParams);
  const Eigen::VectorXd d = j.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd js = j * d.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd info_inv =
      (js.transpose() * js).completeOrthogonalDecomposition().pseudoInverse();
  Eigen::VectorXd se(kParams);
  for (int i = 0; i < kParams; ++i) se(i) = std::sqrt(sigma2 * info_inv(i, i)) / d(i);
  e.plant = to_plant(p);
  e.velocity_gain = interval(p(0), se(0), o.confidence_z);
  e.omega_h = interval(p(1), se(1), o.confidence_z);
  e.zeta_h = interval(p(2), se(2), o.confidence_z);
  e.residual_rms = std::sqrt(res.squaredNorm() / n);
  e.nrms = e.residual_rms / y_std;
  e.vaf = 1.0 - ((res.array() - res.mean()).square().mean()) / (y_std * y_std);

  // Excitation: the (ln wh, ln zeta) columns with Kv and the initial state projected out.
  Eigen::MatrixXd others(j.rows(), 4), mode(j.rows(), 2);
  others << j.col(0), j.col(3), j.col(4), j.col(5);
  mode << j.col(1), j.col(2);
  const Eigen::MatrixXd q =
      others.householderQr().householderQ() * Eigen::MatrixXd::Identity(j.rows(), 4);
  const Eigen::MatrixXd perp = mode - q * (q.transpose() * mode);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(perp);
  e.mode_sensitivity = svd.singularValues().minCoeff() / (std::sqrt(n) * y_std);
  e.excited = e.mode_sensitivity >= o.min_mode_sensitivity;
  e.ok = true;
  char buf[256];
  if (e.excited) {
    std::snprintf(buf, sizeof buf, "identified (VAF %.6f, mode sensitivity %.3g)", e.vaf,
                  e.mode_sensitivity);
  } else {
    std::snprintf(buf, sizeof buf,
                  "the record does not excite the hydraulic mode (mode sensitivity %.3g < %.3g): "
                  "omega_h and zeta_h are not determined by it; only Kv is meaningful",
                  e.mode_sensitivity, o.min_mode_sensitivity);
  }
  e.message = buf;
  return e;
}

std::string format_estimate(const Estimate& e) {
  if (!e.ok) return "identification failed: " + e.message + "\n";
  std::string out;
  char buf[256];
  auto line = [&](const char* name, const char* unit, const Interval& i) {
    std::snprintf(buf, sizeof buf, "%-8s %12.6g %-6s 95%% CI [%.6g, %.6g]\n", name, i.value, unit,
                  i.lower, i.upper);
    out += buf;
  };
  line("Kv", "1/s", e.velocity_gain);
  line("omega_h", "rad/s", e.omega_h);
  line("zeta_h", "-", e.zeta_h);
  std::snprintf(buf, sizeof buf, "fit: VAF %.6f, NRMS %.3g, residual rms %.3g m, %zu samples\n",
                e.vaf, e.nrms, e.residual_rms, e.samples);
  out += buf;
  out += e.message + "\n";
  return out;
}

}  // namespace bolter::identification
