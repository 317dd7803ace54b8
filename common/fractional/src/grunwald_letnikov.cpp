#include "bolter/fractional/grunwald_letnikov.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::fractional {

std::vector<double> grunwald_letnikov_weights(double alpha, std::size_t count) {
  std::vector<double> w(count);
  if (count == 0) return w;
  w[0] = 1.0;
  for (std::size_t k = 1; k < count; ++k) {
    w[k] = w[k - 1] * (1.0 - (alpha + 1.0) / static_cast<double>(k));
  }
  return w;
}

GrunwaldLetnikov::GrunwaldLetnikov(double alpha, double step_s, std::size_t memory)
    : alpha_(alpha), h_(step_s), memory_(memory) {
  if (!(std::isfinite(alpha) && alpha > -1.0 && alpha < 2.0)) {
    throw std::invalid_argument("grunwald_letnikov: alpha must be finite and in (-1, 2), got " +
                                std::to_string(alpha));
  }
  if (!(std::isfinite(step_s) && step_s > 0.0)) {
    throw std::invalid_argument("grunwald_letnikov: step_s must be finite and > 0, got " +
                                std::to_string(step_s));
  }
  if (memory < 1) {
    throw std::invalid_argument("grunwald_letnikov: memory must be >= 1 sample");
  }
  scale_ = std::pow(step_s, -alpha);
  const std::vector<double> w = grunwald_letnikov_weights(alpha, memory);
  reversed_weights_.assign(w.rbegin(), w.rend());
  history_.assign(2 * memory, 0.0);
  head_ = 0;
}

double GrunwaldLetnikov::step(double x) noexcept {
  const std::size_t m = memory_;
  head_ = head_ + 1 == m ? 0 : head_ + 1;
  history_[head_] = x;
  history_[head_ + m] = x;
  // Window oldest..newest = history_[head_ + 1 .. head_ + m]. Four independent accumulators
  // break the add dependency chain; the summation order is fixed, so results are reproducible.
  const double* h = history_.data() + head_ + 1;
  const double* w = reversed_weights_.data();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t j = 0;
  for (; j + 4 <= m; j += 4) {
    s0 += w[j] * h[j];
    s1 += w[j + 1] * h[j + 1];
    s2 += w[j + 2] * h[j + 2];
    s3 += w[j + 3] * h[j + 3];
  }
  for (; j < m; ++j) s0 += w[j] * h[j];
  return scale_ * ((s0 + s1) + (s2 + s3));
}

void GrunwaldLetnikov::reset() noexcept { std::fill(history_.begin(), history_.end(), 0.0); }

void GrunwaldLetnikov::fill(double x) noexcept { std::fill(history_.begin(), history_.end(), x); }

double GrunwaldLetnikov::steady_state_gain() const noexcept {
  double s = 0.0;
  for (double w : reversed_weights_) s += w;
  return scale_ * s;
}

std::complex<double> GrunwaldLetnikov::response(double omega) const {
  std::complex<double> s(0.0, 0.0);
  for (std::size_t k = 0; k < memory_; ++k) {
    s += reversed_weights_[memory_ - 1 - k] * std::polar(1.0, -omega * h_ * static_cast<double>(k));
  }
  return scale_ * s;
}

}  // namespace bolter::fractional
