#include "bolter/identification/deadband.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace bolter::identification {
namespace {

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("dead-band estimate: " + what);
}

void validate(const Record& r, const DeadbandOptions& o, std::size_t h) {
  if (!(std::isfinite(r.sample_time_s) && r.sample_time_s > 0.0)) {
    bad("sample_time_s must be finite and > 0");
  }
  if (r.u.size() != r.y.size()) bad("the record needs one valve command per position");
  if (!(std::isfinite(o.rest_speed_m_s) && o.rest_speed_m_s > 0.0)) {
    bad("rest_speed_m_s must be finite and > 0");
  }
  if (!(std::isfinite(o.window_s) && o.window_s > 0.0) || h < 1) {
    bad("window_s must be finite and at least one sample");
  }
  if (!(std::isfinite(o.velocity_gain) && o.velocity_gain >= 0.0)) {
    bad("velocity_gain must be finite and >= 0");
  }
  if (r.y.size() < 3 * h + 1) {
    bad("the record (" + std::to_string(r.y.size()) + " samples) is shorter than three windows (" +
        std::to_string(3 * h + 1) + " samples)");
  }
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    if (!std::isfinite(r.u[k]) || !std::isfinite(r.y[k])) {
      bad("non-finite value at sample " + std::to_string(k));
    }
  }
}

}  // namespace

DeadbandEstimate estimate_deadband(const Record& r, const DeadbandOptions& o) {
  const auto h = static_cast<std::size_t>(std::lround(o.window_s / r.sample_time_s));
  validate(r, o, h);
  const std::size_t n = r.y.size();
  const double delta = o.rest_speed_m_s * static_cast<double>(h) * r.sample_time_s;
  // rest[k]: range of y over [k - h, k] at most delta (k >= h).
  std::vector<char> rest(n, 0);
  for (std::size_t k = h; k < n; ++k) {
    const auto [lo, hi] = std::minmax_element(r.y.begin() + static_cast<long>(k - h),
                                              r.y.begin() + static_cast<long>(k + 1));
    rest[k] = *hi - *lo <= delta;
  }
  DeadbandEstimate e;
  double lower = 0.0;
  double upper = std::numeric_limits<double>::infinity();
  bool counted = false;  // this onset (rest at k - h) already counted
  for (std::size_t k = 2 * h; k < n; ++k) {
    // u[i] acts over [i, i+1): the commands before y[k] are u[k-2h .. k-1].
    if (rest[k]) {
      double least = std::numeric_limits<double>::infinity();
      const double sign = r.u[k - 1] > 0.0 ? 1.0 : -1.0;
      for (std::size_t i = k - 2 * h; i < k; ++i) least = std::min(least, sign * r.u[i]);
      if (least > 0.0) {
        ++e.rest_windows;
        lower = std::max(lower, least);
      }
    }
    if (rest[k]) counted = false;
    if (k >= 3 * h && rest[k - h] && !counted) {
      const double moved = r.y[k] - r.y[k - h];
      if (std::abs(moved) > delta) {
        counted = true;
        const double dir = moved > 0.0 ? 1.0 : -1.0;
        double most = -std::numeric_limits<double>::infinity();
        for (std::size_t i = k - 3 * h; i < k; ++i) most = std::max(most, dir * r.u[i]);
        if (most > 0.0) {
          ++e.onsets;
          upper = std::min(upper, most);
        }
      }
    }
  }
  if (o.velocity_gain > 0.0 && lower > 0.0) {
    lower = std::max(0.0, lower - 2.0 * o.rest_speed_m_s / o.velocity_gain);
  }
  e.lower = lower;
  e.upper = upper;
  e.determined = e.onsets > 0 && e.rest_windows > 0 && lower <= upper;
  e.value = std::isfinite(upper) ? 0.5 * (lower + upper) : lower;
  if (lower > upper) {
    e.message =
        "inconsistent: the joint rested under a larger command than one that started it (an end "
        "stop or a load held it); no dead band";
  } else if (e.determined) {
    e.message = "dead band bracketed by onsets of motion and rest under command";
  } else if (e.onsets == 0) {
    e.message = "no onset of motion from rest in the record: only a lower bound";
  } else {
    e.message = "no rest window under a non-zero command: only an upper bound (the lower is 0)";
  }
  return e;
}

std::string format_deadband(const DeadbandEstimate& e) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-8s %12.6g %-6s bracket [%.6g, %.6g] (%zu onsets, %zu rest)\n",
                "deadband", e.value, "-", e.lower, e.upper, e.onsets, e.rest_windows);
  return std::string(buf) + e.message + "\n";
}

}  // namespace bolter::identification
