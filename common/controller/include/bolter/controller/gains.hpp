#pragma once
// Continuous-time controller laws, the contract shared by the tuner, the stability analysis and
// the discrete controllers (which approximate these):
//
//   pd    : C(s) = Kp (1 + Kd s / (1 + Tf s))                    (Tf = 0: ideal derivative)
//   pid   : C(s) = Kp (1 + Ki / s + Kd s / (1 + Tf s))
//   fopd  : C(s) = Kp (1 + Kd s^mu)                               paper eq. 3, mu in (0, 2)
//   fopid : C(s) = Kp (1 + Ki s^-lambda + Kd s^mu)                paper eq. 2, lambda, mu in (0, 2)
//
// s^a is the principal branch exp(a Log s), so C(jw) = Kp (1 + Kd w^mu e^{j mu pi/2}) on the
// imaginary axis.
#include <cmath>
#include <complex>
#include <string_view>

namespace bolter::controller {

enum class ControllerType { kPd, kPid, kFoPd, kFoPid };

struct ControllerGains {
  ControllerType type = ControllerType::kFoPd;
  double kp = 0.0;                   // proportional gain, input units per m of error
  double ki = 0.0;                   // integral gain (pid: 1/s; fopid: 1/s^lambda)
  double kd = 0.0;                   // derivative gain (pd/pid: s; fopd/fopid: s^mu)
  double lambda = 1.0;               // integral order (fopid only)
  double mu = 1.0;                   // derivative order (fopd/fopid; 1 for integer laws)
  double derivative_filter_s = 0.0;  // Tf of the integer derivative filter, s (pd/pid only)

  // Exact value of C(s) at a complex s (s != 0 for laws with an integral).
  std::complex<double> evaluate(std::complex<double> s) const {
    using C = std::complex<double>;
    switch (type) {
      case ControllerType::kPd:
        return kp * (1.0 + kd * s / (1.0 + derivative_filter_s * s));
      case ControllerType::kPid:
        return kp * (1.0 + ki / s + kd * s / (1.0 + derivative_filter_s * s));
      case ControllerType::kFoPd:
        return kp * (1.0 + kd * std::pow(s, C(mu, 0.0)));
      case ControllerType::kFoPid:
        return kp * (1.0 + ki * std::pow(s, C(-lambda, 0.0)) + kd * std::pow(s, C(mu, 0.0)));
    }
    return {0.0, 0.0};
  }
};

}  // namespace bolter::controller
