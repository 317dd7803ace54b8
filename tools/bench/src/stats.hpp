// Summary statistics of a set of round-trip times.
#pragma once

#include <cstdint>
#include <vector>

namespace bolter::bench {

struct RttStats {
  std::size_t count = 0;
  double min_us = 0.0;
  double median_us = 0.0;
  double mean_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

// Nearest-rank percentiles: the p-th percentile is the smallest value with at least p % of the
// samples at or below it (so p99 of 20 000 samples is the 19 800th smallest). Empty input gives
// all zeros with count 0.
RttStats summarize(std::vector<std::int64_t> rtt_ns);

// Nearest-rank percentile of an already sorted, non-empty vector, p in (0, 100].
std::int64_t nearest_rank(const std::vector<std::int64_t>& sorted, double p);

}  // namespace bolter::bench
