#include "bolter/shaping/sampled_shaper.hpp"

#include <algorithm>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace bolter::shaping {

void SampledShaper::configure(const Shaper& shaper, double ts_s) {
  if (!std::isfinite(ts_s) || ts_s <= 0.0) {
    throw std::invalid_argument("SampledShaper: sample time must be finite and > 0 s, got " +
                                std::to_string(ts_s));
  }
  if (shaper.impulses.empty()) throw std::invalid_argument("SampledShaper: shaper has no impulses");
  std::map<std::size_t, double> weights;
  double prev = 0.0;
  for (const auto& imp : shaper.impulses) {
    if (!std::isfinite(imp.time_s) || !std::isfinite(imp.amplitude) || imp.time_s < 0.0 ||
        imp.time_s < prev) {
      throw std::invalid_argument(
          "SampledShaper: impulse times must be finite, >= 0 and sorted; amplitudes finite");
    }
    prev = imp.time_s;
    // Linear split between the neighbouring grid points keeps sum A and sum A t.
    const double pos = imp.time_s / ts_s;
    const double k = std::floor(pos);
    const double f = pos - k;
    const auto ki = static_cast<std::size_t>(k);
    weights[ki] += (1.0 - f) * imp.amplitude;
    if (f > 0.0) weights[ki + 1] += f * imp.amplitude;
  }
  taps_.clear();
  for (const auto& [d, w] : weights) {
    if (w != 0.0) taps_.push_back({d, w});
  }
  const std::size_t needed = taps_.back().delay_samples + 1;
  std::size_t size = 1;
  while (size < needed) size <<= 1;  // power of two: index arithmetic by mask
  history_.assign(size, 0.0);
  head_ = 0;
  ts_ = ts_s;
}

void SampledShaper::reset(double value) noexcept {
  for (auto& h : history_) h = value;
}

double SampledShaper::update(double setpoint) noexcept {
  if (history_.empty()) return setpoint;  // unconfigured: pass through
  const std::size_t mask = history_.size() - 1;
  head_ = (head_ + 1) & mask;
  history_[head_] = setpoint;
  double out = 0.0;
  for (const auto& tap : taps_) out += tap.weight * history_[(head_ - tap.delay_samples) & mask];
  return out;
}

double SampledShaper::output() const noexcept {
  if (history_.empty()) return 0.0;
  const std::size_t mask = history_.size() - 1;
  double out = 0.0;
  for (const auto& tap : taps_) out += tap.weight * history_[(head_ - tap.delay_samples) & mask];
  return out;
}

void SampledShaper::take_history(const SampledShaper& from) noexcept {
  if (history_.empty() || from.history_.empty()) return;
  const std::size_t mine = history_.size() - 1, theirs = from.history_.size() - 1;
  for (std::size_t age = 0; age < history_.size(); ++age) {
    const std::size_t a = std::min(age, theirs);  // older than `from` remembers: its oldest
    history_[(head_ - age) & mine] = from.history_[(from.head_ - a) & theirs];
  }
}

std::vector<Impulse> SampledShaper::effective_impulses() const {
  std::vector<Impulse> out;
  out.reserve(taps_.size());
  for (const auto& tap : taps_)
    out.push_back({static_cast<double>(tap.delay_samples) * ts_, tap.weight});
  return out;
}

double SampledShaper::residual_bound(const Shaper& shaper, double ts_s) {
  if (!std::isfinite(ts_s) || ts_s <= 0.0) {
    throw std::invalid_argument("SampledShaper::residual_bound: sample time must be > 0");
  }
  const double w = shaper.omega_rad_s;
  const double zw = shaper.zeta * w;
  const double t_last = shaper.duration_s();
  double bound = 0.0;
  for (const auto& imp : shaper.impulses) {
    const double pos = imp.time_s / ts_s;
    const double f = pos - std::floor(pos);
    bound += std::abs(imp.amplitude) * f * (1.0 - f) * 0.5 * (w * ts_s) * (w * ts_s) *
             std::exp(zw * (imp.time_s - t_last + ts_s));
  }
  return bound;
}

}  // namespace bolter::shaping
