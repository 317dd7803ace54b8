#include "bolter/fractional/sos_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bolter::fractional {
namespace {

// Tustin image of (s + z)/(s + p), normalised to a leading denominator coefficient of 1:
// ((c + z) + (z - c) q) / ((c + p) + (p - c) q).
struct FirstOrder {
  double n0, n1, d1;
};

FirstOrder tustin_factor(double z, double p, double c) {
  const double d0 = c + p;
  return {(c + z) / d0, (z - c) / d0, (p - c) / d0};
}

}  // namespace

SosFilter SosFilter::tustin(const RealZpk& zpk, double sample_time_s, double prewarp_rad_s) {
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0.0)) {
    throw std::invalid_argument("sos_filter: sample_time_s must be finite and > 0, got " +
                                std::to_string(sample_time_s));
  }
  const double nyquist = std::numbers::pi / sample_time_s;
  if (!(std::isfinite(prewarp_rad_s) && prewarp_rad_s >= 0.0 && prewarp_rad_s < nyquist)) {
    throw std::invalid_argument("sos_filter: prewarp_rad_s must be in [0, pi/Ts) = [0, " +
                                std::to_string(nyquist) + "), got " +
                                std::to_string(prewarp_rad_s));
  }
  if (zpk.zeros.size() != zpk.poles.size()) {
    throw std::invalid_argument("sos_filter: the RealZpk must have as many zeros as poles");
  }
  if (zpk.zeros.size() > 2 * kMaxSections) {
    throw std::invalid_argument("sos_filter: more than " + std::to_string(2 * kMaxSections) +
                                " first-order factors");
  }
  for (std::size_t i = 0; i < zpk.zeros.size(); ++i) {
    if (!(zpk.zeros[i] >= 0.0 && std::isfinite(zpk.zeros[i]) && zpk.poles[i] > 0.0 &&
          std::isfinite(zpk.poles[i]))) {
      throw std::invalid_argument("sos_filter: zeros must be >= 0 and poles > 0 (stable)");
    }
  }
  const double c = prewarp_rad_s > 0.0
                       ? prewarp_rad_s / std::tan(0.5 * prewarp_rad_s * sample_time_s)
                       : 2.0 / sample_time_s;

  // Sorting zeros and poles separately pairs each pole with a near zero (for Oustaloup they
  // interleave), so every first-order factor's gain lies between its DC and high-frequency values.
  // A section then takes the lowest and the highest remaining factor: two poles near z = 1 in one
  // direct-form section would make its coefficients ill-conditioned (a relative rounding of 1e-16
  // in a1 ~ -2 moves such a pole pair by ~1e-8), one such pole per section keeps it at ~1e-12.
  std::vector<double> zeros = zpk.zeros;
  std::vector<double> poles = zpk.poles;
  std::sort(zeros.begin(), zeros.end());
  std::sort(poles.begin(), poles.end());

  SosFilter f;
  f.sample_time_ = sample_time_s;
  f.gain_ = zpk.gain;
  const std::size_t n = zeros.size();
  for (std::size_t lo = 0, hi = n; lo < hi; ++lo) {
    --hi;
    const FirstOrder a = tustin_factor(zeros[lo], poles[lo], c);
    Biquad& bq = f.sections_[f.count_++];
    if (lo < hi) {
      const FirstOrder b = tustin_factor(zeros[hi], poles[hi], c);
      bq.b0 = a.n0 * b.n0;
      bq.b1 = a.n0 * b.n1 + a.n1 * b.n0;
      bq.b2 = a.n1 * b.n1;
      bq.a1 = a.d1 + b.d1;
      bq.a2 = a.d1 * b.d1;
    } else {
      bq.b0 = a.n0;
      bq.b1 = a.n1;
      bq.b2 = 0.0;
      bq.a1 = a.d1;
      bq.a2 = 0.0;
    }
  }
  return f;
}

void SosFilter::reset() noexcept {
  for (auto& s : state_) s = {0.0, 0.0};
}

void SosFilter::set_steady_state(double x) noexcept {
  double v = x;
  for (std::size_t i = 0; i < count_; ++i) {
    const Biquad& c = sections_[i];
    const double y = v * (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
    state_[i][1] = c.b2 * v - c.a2 * y;
    state_[i][0] = c.b1 * v - c.a1 * y + state_[i][1];
    v = y;
  }
}

double SosFilter::dc_gain() const noexcept {
  double g = gain_;
  for (std::size_t i = 0; i < count_; ++i) {
    const Biquad& c = sections_[i];
    g *= (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
  }
  return g;
}

std::complex<double> SosFilter::response(double omega) const {
  const std::complex<double> q = std::polar(1.0, -omega * sample_time_);
  std::complex<double> h(gain_, 0.0);
  for (std::size_t i = 0; i < count_; ++i) {
    const Biquad& c = sections_[i];
    h *= (c.b0 + q * (c.b1 + q * c.b2)) / (1.0 + q * (c.a1 + q * c.a2));
  }
  return h;
}

std::vector<std::complex<double>> SosFilter::poles() const {
  // Poles in z of 1 + a1 z^-1 + a2 z^-2, i.e. roots of z^2 + a1 z + a2.
  std::vector<std::complex<double>> out;
  for (std::size_t i = 0; i < count_; ++i) {
    const Biquad& c = sections_[i];
    if (c.a2 == 0.0) {
      out.emplace_back(-c.a1, 0.0);
      continue;
    }
    const std::complex<double> disc = std::sqrt(std::complex<double>(c.a1 * c.a1 - 4.0 * c.a2));
    out.push_back(0.5 * (-c.a1 + disc));
    out.push_back(0.5 * (-c.a1 - disc));
  }
  return out;
}

}  // namespace bolter::fractional
