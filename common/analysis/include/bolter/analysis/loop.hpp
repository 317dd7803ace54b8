#pragma once
// The loop under analysis: plant G(s) (eq. 1) with controller C(s) in unity feedback,
//   L(s) = C(s) G(s),   T(s) = L / (1 + L),
// and its characteristic function written without poles as a "fractional polynomial"
//   Q(s) = sum_k c_k s^(a_k)   (real a_k >= 0, principal branch s^a = exp(a Log s)),
// with L = N / D and Q = D + N, so T = N / Q. Q is analytic in the plane cut along (-inf, 0]
// and continuous at 0, so the closed-loop poles on the principal sheet are exactly its zeros.
#include <complex>
#include <string_view>
#include <vector>

#include "bolter/controller/gains.hpp"
#include "bolter/plant/linear_plant.hpp"

namespace bolter::analysis {

using bolter::controller::ControllerGains;
using bolter::controller::ControllerType;
using bolter::plant::LinearPlant;
using Complex = std::complex<double>;

// Throw std::invalid_argument naming the field: Kv, wh must be finite and > 0; zeta_h finite and
// > 0 (poles on the imaginary axis are not analysed); kp finite and > 0; kd finite and >= 0;
// ki finite and > 0 for pid/fopid;
// mu, lambda in (0, 2) for fractional laws; derivative filter finite and >= 0.
void validate(const LinearPlant& plant);
void validate(const ControllerGains& gains);

// Exact L(s) = C(s) G(s) (the two contract headers' evaluate()).
Complex open_loop(const LinearPlant& plant, const ControllerGains& gains, Complex s);
// Exact T(s) = L / (1 + L).
Complex closed_loop(const LinearPlant& plant, const ControllerGains& gains, Complex s);

struct FractionalTerm {
  double coefficient = 0.0;
  double exponent = 0.0;  // >= 0
};

class FractionalPolynomial {
 public:
  FractionalPolynomial() = default;
  explicit FractionalPolynomial(std::vector<FractionalTerm> terms);  // merges equal exponents

  const std::vector<FractionalTerm>& terms() const { return terms_; }
  // Principal branch value at s (s = 0 allowed).
  Complex evaluate(Complex s) const;
  // Value at s = r exp(j theta) for any theta (also on the lips theta = +-pi of the cut).
  Complex evaluate_polar(double r, double theta) const;
  // dQ/ds, principal branch (s != 0).
  Complex derivative(Complex s) const;
  double max_exponent() const;
  bool integer_orders() const;  // all exponents integers: no branch cut
  // Radius beyond which the highest term dominates the sum of the others: no zeros outside it.
  double root_radius_bound() const;

 private:
  std::vector<FractionalTerm> terms_;  // sorted by exponent
};

FractionalPolynomial characteristic_function(const LinearPlant& plant,
                                             const ControllerGains& gains);  // Q
FractionalPolynomial closed_loop_numerator(const LinearPlant& plant,
                                           const ControllerGains& gains);  // N

}  // namespace bolter::analysis
