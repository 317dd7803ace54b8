#include "bolter/metrics/tracking.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::metrics {

TrackingStats tracking_error(std::span<const double> reference, std::span<const double> actual) {
  if (reference.size() != actual.size()) {
    throw std::invalid_argument("tracking_error: reference and actual differ in length (" +
                                std::to_string(reference.size()) + " vs " +
                                std::to_string(actual.size()) + ")");
  }
  if (reference.empty()) throw std::invalid_argument("tracking_error: no samples");
  TrackingStats s;
  s.samples = reference.size();
  double sum = 0.0;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    if (!std::isfinite(reference[k]) || !std::isfinite(actual[k])) {
      throw std::invalid_argument("tracking_error: non-finite sample at index " +
                                  std::to_string(k));
    }
    const double e = reference[k] - actual[k];
    sum += e;
    sum_sq += e * e;
    s.max_abs = std::max(s.max_abs, std::abs(e));
  }
  const auto n = static_cast<double>(s.samples);
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  return s;
}

}  // namespace bolter::metrics
