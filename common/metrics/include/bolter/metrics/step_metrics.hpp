#pragma once
// Step-response figures of merit computed from a sampled response y(t_k).
//
// With y0 = y(t_0) and the final value y_f (given, or the last sample), the step size is
// S = y_f - y0 and every level is taken relative to it, so negative steps work the same way:
//   peak            the extreme value of y in the step direction, at peak_time_s
//   overshoot_pct   100 (peak - y_f) / S, floored at 0 (relative to the FINAL value)
//   rise_time_s     from the first crossing of y0 + 0.1 S to the first crossing of y0 + 0.9 S,
//                   crossing instants linearly interpolated between samples
//   settling        the LAST exit from the band |y - y_f| <= band |S|: the interpolated instant
//   after
//                   the last sample outside the band (t_0 if never outside; empty if the last
//                   sample is outside, i.e. not settled within the record)
//   steady_state_error  setpoint - y_f
#include <optional>
#include <span>

namespace bolter::metrics {

struct StepMetricsOptions {
  double setpoint = 1.0;              // commanded final value, for steady_state_error
  std::optional<double> final_value;  // known y_f (e.g. the DC gain); else the last sample
};

struct StepMetrics {
  double initial_value = 0.0;
  double final_value = 0.0;
  double peak = 0.0;
  double peak_time_s = 0.0;
  double overshoot_pct = 0.0;
  std::optional<double> rise_time_s;           // empty if 90 % is never reached
  std::optional<double> settling_time_2pct_s;  // empty if not settled within the record
  std::optional<double> settling_time_5pct_s;
  double steady_state_error = 0.0;
};

// Throws std::invalid_argument for mismatched or too short (< 2) spans, non-increasing time,
// non-finite samples, or a zero step (y_f == y0).
StepMetrics step_metrics(std::span<const double> time_s, std::span<const double> y,
                         const StepMetricsOptions& options = {});

// Settling time for an arbitrary band fraction (0.02 for 2 %), same rule as above.
std::optional<double> settling_time(std::span<const double> time_s, std::span<const double> y,
                                    double band_fraction, double initial_value, double final_value);

}  // namespace bolter::metrics
