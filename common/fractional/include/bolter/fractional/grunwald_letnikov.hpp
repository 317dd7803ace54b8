#pragma once
// Gruenwald-Letnikov fractional derivative of order alpha with a finite memory (the
// short-memory principle, Podlubny 1999 sec. 7.3):
//
//   D^alpha x(t_n) ~ h^-alpha sum_{k=0}^{M-1} w_k x_{n-k},   w_0 = 1,
//   w_k = w_{k-1} (1 - (alpha + 1) / k)       (= (-1)^k binom(alpha, k)),
//
// h = sample time, M = memory length in samples. Samples before the first step() are zero
// (Riemann-Liouville start at rest) unless fill() sets a constant history. The weights of
// order alpha are the convolution of those of 1 and alpha - 1, so orders in [1, 2) need no
// special treatment. Negative orders (fractional integrals, weights decaying like k^(-alpha-1))
// are accepted but converge slowly with M.
//
// The history is a doubled ring buffer (each sample stored at i and i + M), so the M most recent
// samples are always contiguous and the sum is a plain dot product with the reversed weights.
// step() does no allocation; the buffers are sized in the constructor.
#include <complex>
#include <cstddef>
#include <vector>

namespace bolter::fractional {

// The first `count` weights w_0 .. w_{count-1}.
std::vector<double> grunwald_letnikov_weights(double alpha, std::size_t count);

class GrunwaldLetnikov {
 public:
  GrunwaldLetnikov() = default;
  // Throws std::invalid_argument naming alpha, step_s or memory.
  GrunwaldLetnikov(double alpha, double step_s, std::size_t memory);

  double step(double x) noexcept;
  void reset() noexcept;         // zero history
  void fill(double x) noexcept;  // constant history x (then step(x) = steady_state_gain() x)

  double steady_state_gain() const noexcept;          // h^-alpha sum_k w_k
  std::complex<double> response(double omega) const;  // h^-alpha sum_k w_k e^{-j omega h k}
  double alpha() const noexcept { return alpha_; }
  double step_size() const noexcept { return h_; }
  std::size_t memory() const noexcept { return memory_; }

 private:
  double alpha_ = 0.0;
  double h_ = 1.0;
  double scale_ = 1.0;  // h^-alpha
  std::size_t memory_ = 0;
  std::vector<double> reversed_weights_;  // reversed_weights_[j] = w_{M-1-j}
  std::vector<double> history_;           // 2 M samples
  std::size_t head_ = 0;                  // newest sample at history_[head_ + M]
};

}  // namespace bolter::fractional
