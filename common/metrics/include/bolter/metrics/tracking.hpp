#pragma once
// Tracking-error statistics of a trajectory: e_k = reference_k - actual_k over all samples.
#include <cstddef>
#include <span>

namespace bolter::metrics {

struct TrackingStats {
  std::size_t samples = 0;
  double rms = 0.0;      // sqrt(mean e^2)
  double max_abs = 0.0;  // max |e|
  double mean = 0.0;     // mean e (bias)
};

// Throws std::invalid_argument for empty or mismatched spans or non-finite samples.
TrackingStats tracking_error(std::span<const double> reference, std::span<const double> actual);

}  // namespace bolter::metrics
