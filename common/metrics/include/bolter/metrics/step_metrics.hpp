#pragma once
// Step-response figures of merit of a sampled response y(t_k): the one definition in bolter
// (common/metrics/README.md).
//
// A step is a commanded move from `start` to `target`, S = target - start. Every figure is
// taken relative to the TARGET, the value that was asked for, not to where the record happens
// to end: for a servo the question is how far it went past the commanded position and when it
// stayed within tolerance of it. A loop with a steady-state error larger than the band thus
// never settles (a final-value reference would hide that error), and a record cut off before
// the loop has settled gives no settling time instead of one about an arbitrary last sample.
// For the type-1 loops in bolter (the plants integrate) target and final value coincide, so
// this is also the textbook final-value definition for them. Levels are fractions of S, so
// a downward step (S < 0) gives the same figures as the mirrored upward one. Times are
// measured from t_0, the first sample (the instant of the step):
//   overshoot_pct  100 max(0, max_k (y_k - target) / S): the sampled peak beyond the target
//   rise_time_s    first crossing of start + 0.9 S minus first crossing of start + 0.1 S
//   settling       the LAST exit from |y - target| <= band |S|: the instant after the last
//                  sample outside the band where the line to the next sample meets the band
//                  edge; 0 if no sample is outside; empty if the last sample is outside
//                  (never settled within the record). Bands 2 % and 5 % of |S|.
//   steady_state_error  target - y(last sample)
// Crossing instants are linearly interpolated between the two samples around them.
#include <optional>
#include <span>

namespace bolter::metrics {

struct StepReference {
  double target = 1.0;          // the commanded value the move is measured against
  std::optional<double> start;  // the value the move starts from; empty: the first sample
};

struct StepMetrics {
  double start = 0.0;
  double target = 0.0;
  double final_value = 0.0;  // the last sample
  double peak = 0.0;         // the sample farthest in the direction of the step
  double peak_time_s = 0.0;
  double overshoot_pct = 0.0;                  // of |S|, beyond the target, >= 0
  std::optional<double> rise_time_s;           // empty: 90 % of the step never reached
  std::optional<double> settling_time_2pct_s;  // empty: not settled within the record
  std::optional<double> settling_time_5pct_s;
  double steady_state_error = 0.0;  // target - final_value
};

// Throws std::invalid_argument for mismatched or too short (< 2) spans, time not strictly
// increasing, non-finite samples, start or target, and a zero step (target == start: there is
// no step size to measure against; a caller that segments a record skips still joints).
StepMetrics step_metrics(std::span<const double> time_s, std::span<const double> y,
                         const StepReference& step);

// Settling time for any band, a fraction of |S| (0.02 for 2 %), by the rule above; also throws
// for a band that is not finite and > 0.
std::optional<double> settling_time(std::span<const double> time_s, std::span<const double> y,
                                    const StepReference& step, double band_fraction);

}  // namespace bolter::metrics
