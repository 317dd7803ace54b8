#pragma once
// A discrete filter as a cascade of second-order sections (direct form II transposed), built
// from a RealZpk by the Tustin transform s = c (1 - z^-1) / (1 + z^-1), c = 2/Ts, or with
// prewarping c = omega_p / tan(omega_p Ts / 2) so the discrete response equals the continuous one
// exactly at omega_p. In general H_d(e^{j w Ts}) = H_c(j c tan(w Ts / 2)) (the tests check this
// identity). A real pole p > 0 maps to z = (c - p)/(c + p), strictly inside the unit circle, so
// a design from a stable RealZpk is always stable.
//
// Storage is a fixed-capacity array: step() never allocates and the object is trivially
// copyable, so a controller can hold it by value.
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>

#include "bolter/fractional/oustaloup.hpp"

namespace bolter::fractional {

// H(q) = (b0 + b1 q + b2 q^2) / (1 + a1 q + a2 q^2), q = z^-1.
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

class SosFilter {
 public:
  static constexpr std::size_t kMaxSections = 20;

  SosFilter() = default;  // identity

  // Throws std::invalid_argument for a bad sample time, prewarp frequency or too many factors.
  static SosFilter tustin(const RealZpk& zpk, double sample_time_s, double prewarp_rad_s = 0.0);

  double step(double x) noexcept {
    double v = x;
    for (std::size_t i = 0; i < count_; ++i) {
      const Biquad& c = sections_[i];
      double* st = state_[i].data();
      const double y = c.b0 * v + st[0];
      st[0] = flush(c.b1 * v - c.a1 * y + st[1]);
      st[1] = flush(c.b2 * v - c.a2 * y);
      v = y;
    }
    return gain_ * v;
  }

  // States decaying towards zero (a loop that has converged exactly, as in a noiseless
  // simulation) would pass through subnormal numbers, whose arithmetic is several times slower;
  // anything below 1e-200 is set to zero instead (deterministic, far below any signal).
  static constexpr double kFlushBelow = 1e-200;
  static double flush(double v) noexcept { return std::abs(v) < kFlushBelow ? 0.0 : v; }

  void reset() noexcept;
  // State of a filter that has seen the constant input x forever (next output = dc_gain() x).
  void set_steady_state(double x) noexcept;

  double dc_gain() const noexcept;
  std::complex<double> response(double omega) const;  // H(e^{j omega Ts})
  std::vector<std::complex<double>> poles() const;    // roots in z of every section
  std::size_t size() const noexcept { return count_; }
  const Biquad& section(std::size_t i) const { return sections_[i]; }
  double gain() const noexcept { return gain_; }
  double sample_time() const noexcept { return sample_time_; }

 private:
  std::array<Biquad, kMaxSections> sections_{};
  std::array<std::array<double, 2>, kMaxSections> state_{};
  std::size_t count_ = 0;
  double gain_ = 1.0;
  double sample_time_ = 0.0;
};

}  // namespace bolter::fractional
