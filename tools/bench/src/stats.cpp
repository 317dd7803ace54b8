#include "stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace bolter::bench {

namespace {
constexpr double kNsPerUs = 1000.0;
}

std::int64_t nearest_rank(const std::vector<std::int64_t>& sorted, double p) {
  const auto n = static_cast<double>(sorted.size());
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * n));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

RttStats summarize(std::vector<std::int64_t> rtt_ns) {
  RttStats s;
  if (rtt_ns.empty()) {
    return s;
  }
  std::sort(rtt_ns.begin(), rtt_ns.end());
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / kNsPerUs; };
  s.count = rtt_ns.size();
  s.min_us = us(rtt_ns.front());
  s.median_us = us(nearest_rank(rtt_ns, 50.0));
  s.p90_us = us(nearest_rank(rtt_ns, 90.0));
  s.p99_us = us(nearest_rank(rtt_ns, 99.0));
  s.max_us = us(rtt_ns.back());
  const double sum =
      std::accumulate(rtt_ns.begin(), rtt_ns.end(), 0.0,
                      [](double a, std::int64_t b) { return a + static_cast<double>(b); });
  s.mean_us = sum / static_cast<double>(rtt_ns.size()) / kNsPerUs;
  return s;
}

}  // namespace bolter::bench
