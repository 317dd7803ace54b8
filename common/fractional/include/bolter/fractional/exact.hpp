#pragma once
// The exact fractional operator s^alpha on the principal branch, the reference every
// approximation in this library is checked against.
#include <complex>

namespace bolter::fractional {

// s^alpha = exp(alpha Log s) (principal branch; s != 0 for alpha <= 0).
std::complex<double> fractional_power(std::complex<double> s, double alpha);

// (j omega)^alpha = omega^alpha e^{j alpha pi / 2} for omega > 0.
std::complex<double> exact_response(double omega, double alpha);

}  // namespace bolter::fractional
