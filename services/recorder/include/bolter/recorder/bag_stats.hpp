#pragma once
// What a recording holds, per topic and per writer: counts, time span, rates and the sample
// sequence numbers' gaps (SampleHeader.seq, "+1 per sample written"). No DDS.
//
// Writers number their samples in one of two ways: one counter per writer (controllers,
// shaper, planner) or one per keyed instance (the plant emulator's seq = tick + 1 for each
// joint). A writer whose numbers repeat across different keys is analysed per instance.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bolter/recorder/bag.hpp"

namespace bolter::recorder {

struct StreamStats {
  std::string writer_guid;
  std::string key;  // the instance when numbered per instance, else empty
  std::uint64_t count = 0;
  std::uint64_t first_seq = 0;
  std::uint64_t last_seq = 0;
  std::uint64_t missing = 0;    // seq numbers between first and last never recorded
  std::uint64_t repeated = 0;   // samples whose seq was already recorded (re-sends)
  std::uint64_t reordered = 0;  // samples with a seq below the previous one
  std::uint64_t gaps = 0;       // runs of missing numbers
};

struct TopicStats {
  std::int64_t id = 0;
  std::string name;
  std::string type_name;
  std::uint64_t count = 0;
  std::uint64_t bytes = 0;
  std::int64_t first_receive_ns = 0;
  std::int64_t last_receive_ns = 0;
  std::size_t writers = 0;
  bool per_instance = false;
  std::uint64_t without_header = 0;  // samples whose seq could not be read
  std::vector<StreamStats> streams;
  double rate_hz() const {
    const double span = static_cast<double>(last_receive_ns - first_receive_ns) * 1e-9;
    return count > 1 && span > 0 ? static_cast<double>(count - 1) / span : 0.0;
  }
  std::uint64_t missing() const {
    std::uint64_t m = 0;
    for (const auto& s : streams) m += s.missing;
    return m;
  }
};

struct BagStats {
  std::vector<TopicStats> topics;  // every topic of the bag, also those without samples
  std::uint64_t samples = 0;
  std::int64_t first_receive_ns = 0;
  std::int64_t last_receive_ns = 0;
  double duration_s() const {
    return samples > 1 ? static_cast<double>(last_receive_ns - first_receive_ns) * 1e-9 : 0.0;
  }
};

// Reads every sample once; progress(done, total) is called every few thousand samples.
BagStats analyze(const Recording& bag,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});

}  // namespace bolter::recorder
