#pragma once
// A shaper run at a fixed control period Ts: push a setpoint sample, get the shaped reference.
//
// Impulse times are generally not multiples of Ts. Rounding them would move the shaper's zeros
// off the design mode; instead each impulse A at t = (k + f) Ts (0 <= f < 1) is split into
// (1 - f) A at k Ts and f A at (k + 1) Ts. That keeps the DC gain (sum of amplitudes) and the
// first moment (sum A t, i.e. the mean delay) exactly, and the error it leaves at the mode is the
// linear-interpolation error of exp(-s t) between grid points:
//   |I_sampled(q) - I(q)| <= sum_i A_i f_i (1 - f_i) (w Ts)^2 / 2 * exp(z w Ts) |exp(q t_i)|,
// so V_sampled <= V_design + residual_bound(...) (derivation in common/analysis/README.md).
//
// Memory is sized in configure(); update() does not allocate.
#include <cstddef>
#include <span>
#include <vector>

#include "bolter/shaping/shaper.hpp"

namespace bolter::shaping {

struct Tap {
  std::size_t delay_samples = 0;  // output uses the input from this many samples ago
  double weight = 0.0;
};

class SampledShaper {
 public:
  SampledShaper() = default;
  SampledShaper(const Shaper& shaper, double ts_s) { configure(shaper, ts_s); }

  // Throws std::invalid_argument for ts <= 0 / not finite, an empty shaper, negative or unsorted
  // impulse times. Leaves the history at 0 (call reset() to start from a held setpoint).
  void configure(const Shaper& shaper, double ts_s);
  // Fills the history with a constant setpoint (bumpless start at the current position).
  void reset(double value) noexcept;
  // One control period: pushes the newest setpoint sample, returns sum_j w_j r[k - d_j].
  double update(double setpoint) noexcept;
  // sum_j w_j r[k - d_j] of the history as it is (the last update()'s output).
  double output() const noexcept;
  // Takes over another shaper's history (a shaper replacing `from` at a tick boundary): the
  // newest samples of `from`, and its oldest where this one remembers longer. No allocation.
  void take_history(const SampledShaper& from) noexcept;

  std::span<const Tap> taps() const { return taps_; }
  // The impulse train the sampled shaper realizes (taps as impulses at d_j Ts).
  std::vector<Impulse> effective_impulses() const;
  double ts_s() const { return ts_; }
  bool configured() const { return !taps_.empty(); }

  // Upper bound on V_sampled(design mode) - V_design(design mode) from the split (header note).
  static double residual_bound(const Shaper& shaper, double ts_s);

 private:
  std::vector<Tap> taps_;
  std::vector<double> history_;  // ring buffer, size max delay + 1
  std::size_t head_ = 0;         // index of the newest sample
  double ts_ = 0.0;
};

}  // namespace bolter::shaping
