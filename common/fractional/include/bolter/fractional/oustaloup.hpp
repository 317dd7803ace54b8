#pragma once
// Continuous-time rational approximations of s^alpha over a band [omega_low, omega_high]
// (README.md in this folder has the derivations and the error bounds the tests use).
//
// Classic Oustaloup (A. Oustaloup et al., IEEE Trans. CAS-I 47(1), 2000), N = order:
//   O(s) = omega_h^alpha * prod_{k=-N..N} (s + z_k) / (s + p_k)
//   z_k = omega_b r^{(k + N + (1 - alpha)/2) / (2N + 1)},
//   p_k = omega_b r^{(k + N + (1 + alpha)/2) / (2N + 1)},   r = omega_h / omega_b.
//   Exactly omega_b^alpha at DC, omega_h^alpha at infinity, and as N -> infinity it tends to the
//   band-limited operator  omega_h^alpha ((s + omega_b) / (s + omega_h))^alpha  (derived in the
//   README by turning the pole-zero sum into an integral), whose phase falls short of
//   alpha pi / 2 by alpha (atan(omega_b / omega) + atan(omega / omega_h)).
//
// Refined Oustaloup (same idea as D. Xue, C. Zhao, Y. Chen, "A modified approximation method of
// fractional order system", IEEE ICMA 2006: correct the band edges with a low-order factor; our
// factors are derived here, the formula usually quoted for Xue's filter only holds when
// omega_b omega_h = 1). Multiply O(s) by first-order Pade [1/1] approximants of the two missing
// edge factors:
//   (1 + s/omega_h)^alpha  ~ (1 + (1+alpha) s / (2 omega_h)) / (1 + (1-alpha) s / (2 omega_h))
//   (s/(s + omega_b))^alpha ~ (s + (1-alpha) omega_b / 2) / (s + (1+alpha) omega_b / 2)
//   Both are exact to second order in (omega/omega_h) resp. (omega_b/omega); the third-order
//   remainder is alpha (1 - alpha^2) / 12 |x|^3.
//
// Orders 1 <= alpha < 2 are realised as s^alpha = s * s^(alpha - 1): the s factor is band-limited
// to  omega_u s / (s + omega_u)  with omega_u = integer_pole_factor * omega_h, so the result stays
// proper. Orders -1 < alpha < 0 (fractional integrals) use the same formulas.
#include <complex>
#include <vector>

namespace bolter::fractional {

inline constexpr int kMaxOustaloupOrder = 16;

enum class OustaloupVariant { kClassic, kRefined };

struct OustaloupSpec {
  double alpha = 0.5;          // operator order, (-1, 2)
  double omega_low = 0.1;      // omega_b, rad/s
  double omega_high = 1000.0;  // omega_h, rad/s
  int order = 5;               // N: 2N + 1 zero/pole pairs, 1..kMaxOustaloupOrder
  OustaloupVariant variant = OustaloupVariant::kClassic;
  double integer_pole_factor = 10.0;  // alpha >= 1 only: omega_u / omega_h, > 1
};

// gain * prod_i (s + zeros[i]) / prod_i (s + poles[i]); real corner frequencies (rad/s),
// zeros >= 0, poles > 0, as many zeros as poles (biproper).
struct RealZpk {
  double gain = 1.0;
  std::vector<double> zeros;
  std::vector<double> poles;

  std::complex<double> evaluate(std::complex<double> s) const;
};

// Throws std::invalid_argument naming the offending field.
void validate(const OustaloupSpec& spec);

RealZpk design_oustaloup(const OustaloupSpec& spec);

}  // namespace bolter::fractional
