#include "bolter/metrics/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace bolter::metrics {
namespace {

void validate_series(std::span<const double> t, std::span<const double> y, const char* who) {
  if (t.size() != y.size()) {
    throw std::invalid_argument(std::string(who) + ": time and value series differ in length (" +
                                std::to_string(t.size()) + " vs " + std::to_string(y.size()) + ")");
  }
  if (t.size() < 2) throw std::invalid_argument(std::string(who) + ": need at least 2 samples");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(y[k])) {
      throw std::invalid_argument(std::string(who) + ": non-finite sample at index " +
                                  std::to_string(k));
    }
    if (k > 0 && !(t[k] > t[k - 1])) {
      throw std::invalid_argument(std::string(who) + ": time must be strictly increasing (index " +
                                  std::to_string(k) + ")");
    }
  }
}

// Linear interpolation of the instant where z crosses `level` between samples k-1 and k.
double crossing(std::span<const double> t, const std::vector<double>& z, std::size_t k,
                double level) {
  const double dz = z[k] - z[k - 1];
  if (dz == 0.0) return t[k];
  return t[k - 1] + (level - z[k - 1]) / dz * (t[k] - t[k - 1]);
}

// z = (y - start) / S: the step goes from 0 to 1 whatever its sign and size.
std::vector<double> normalized(std::span<const double> y, double start, double target) {
  std::vector<double> z(y.size());
  const double step = target - start;
  for (std::size_t k = 0; k < y.size(); ++k) z[k] = (y[k] - start) / step;
  return z;
}

// The start (given, or the first sample) after checking the record and the step.
double checked_start(std::span<const double> t, std::span<const double> y,
                     const StepReference& step, const char* who) {
  validate_series(t, y, who);
  const double start = step.start.value_or(y.front());
  if (!std::isfinite(start) || !std::isfinite(step.target)) {
    throw std::invalid_argument(std::string(who) + ": start and target must be finite");
  }
  if (step.target == start) {
    throw std::invalid_argument(std::string(who) + ": zero step (target equals start " +
                                std::to_string(start) + "): no step size to measure against");
  }
  return start;
}

std::optional<double> first_crossing(std::span<const double> t, const std::vector<double>& z,
                                     double level) {
  if (z[0] >= level) return t[0];
  for (std::size_t k = 1; k < z.size(); ++k) {
    if (z[k] >= level) return crossing(t, z, k, level);
  }
  return std::nullopt;
}

// Measured from t_0 (the instant of the step).
std::optional<double> settling_normalized(std::span<const double> t, const std::vector<double>& z,
                                          double band) {
  std::size_t last_out = z.size();
  for (std::size_t k = z.size(); k-- > 0;) {
    if (std::abs(z[k] - 1.0) > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == z.size()) return 0.0;               // never outside the band
  if (last_out + 1 == z.size()) return std::nullopt;  // still outside at the end of the record
  const double level = z[last_out] > 1.0 ? 1.0 + band : 1.0 - band;
  return crossing(t, z, last_out + 1, level) - t[0];
}

}  // namespace

std::optional<double> settling_time(std::span<const double> time_s, std::span<const double> y,
                                    const StepReference& step, double band_fraction) {
  const double start = checked_start(time_s, y, step, "settling_time");
  if (!std::isfinite(band_fraction) || band_fraction <= 0.0) {
    throw std::invalid_argument("settling_time: band fraction must be finite and > 0");
  }
  return settling_normalized(time_s, normalized(y, start, step.target), band_fraction);
}

StepMetrics step_metrics(std::span<const double> time_s, std::span<const double> y,
                         const StepReference& step) {
  StepMetrics m;
  m.start = checked_start(time_s, y, step, "step_metrics");
  m.target = step.target;
  m.final_value = y.back();
  const auto z = normalized(y, m.start, m.target);
  std::size_t kpeak = 0;
  for (std::size_t k = 1; k < z.size(); ++k) {
    if (z[k] > z[kpeak]) kpeak = k;
  }
  m.peak = y[kpeak];
  m.peak_time_s = time_s[kpeak] - time_s[0];
  m.overshoot_pct = std::max(0.0, 100.0 * (z[kpeak] - 1.0));
  const auto t10 = first_crossing(time_s, z, 0.1);
  const auto t90 = first_crossing(time_s, z, 0.9);
  if (t10 && t90) m.rise_time_s = *t90 - *t10;
  m.settling_time_2pct_s = settling_normalized(time_s, z, 0.02);
  m.settling_time_5pct_s = settling_normalized(time_s, z, 0.05);
  m.steady_state_error = m.target - m.final_value;
  return m;
}

}  // namespace bolter::metrics
